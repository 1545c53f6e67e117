#include "scenario_argument.hpp"

#include <filesystem>

#include "uavplan/core/input_error.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::cli {

Scenario load_scenario_argument(const std::string& argument) {
  if (argument.empty() || argument == "-") return builtin_paper_mountain();
  std::filesystem::path path(argument);
  if (std::filesystem::is_directory(path)) {
    path /= "scenario.yaml";
    if (!std::filesystem::is_regular_file(path)) {
      throw InputError(path.string(), "", "missing: a run directory must hold scenario.yaml");
    }
  }
  return load_scenario_file(path);
}

}  // namespace uavplan::cli
