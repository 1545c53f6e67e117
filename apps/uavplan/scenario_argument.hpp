#pragma once
// How every subcommand names its scenario, so they all agree: omitted or "-" is the
// built-in paper-mountain scene, a directory is a run directory (its scenario.yaml),
// anything else is a scenario file.
#include <string>

#include "uavplan/scenario/scenario.hpp"

namespace uavplan::cli {

inline constexpr const char* scenario_argument_help =
    "scenario file, run directory (its scenario.yaml), or '-' for the built-in "
    "paper-mountain scene (the default)";

Scenario load_scenario_argument(const std::string& argument);

}  // namespace uavplan::cli
