#pragma once
// The library names its own fields in an InputError (a call's parameter, "format",
// "local_replanner"); the program tells the user which of its options set that field.
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "uavplan/core/input_error.hpp"

namespace uavplan::cli {

/// A library field and the command-line option that sets it.
struct FieldOption {
  std::string_view field;
  std::string_view option;
};

/// Runs f(); an InputError naming one of the fields is thrown again naming its option
/// instead (same file and reason); any other error passes unchanged.
template <class F>
decltype(auto) naming_options(std::initializer_list<FieldOption> fields, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError& e) {
    for (const FieldOption& fo : fields) {
      if (e.field() == fo.field) throw InputError(e.file(), std::string(fo.option), e.reason());
    }
    throw;
  }
}

}  // namespace uavplan::cli
