#pragma once
// Shared by the libFuzzer targets: the input as text, and the one exception a reader may
// throw for bad input. Anything else that escapes (another exception, a crash, a sanitizer
// report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "uavplan/core/input_error.hpp"

namespace uavplan::fuzz {

/// Larger inputs are skipped: the readers below without a size cap of their own would
/// only spend the time on reading more lines of the same kind.
inline constexpr std::size_t max_input_bytes = std::size_t(1) << 20;

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Runs read(text); an InputError is the documented answer to bad input and is ignored.
template <class Read>
int run_reader(const std::uint8_t* data, std::size_t size, Read read) {
  if (size > max_input_bytes) return 0;
  try {
    read(as_text(data, size));
  } catch (const InputError&) {}
  return 0;
}

}  // namespace uavplan::fuzz
