#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

/// Reads a YAML scenario file (docs/scenario-format.md). Every problem, from a YAML
/// syntax error to a start inside terrain, throws InputError naming the file, the field
/// (dotted path, e.g. "map.peaks[2].height_m") and the reason.
Scenario load_scenario_file(const std::filesystem::path& path);
/// Same, from text; source_name is used in messages.
Scenario load_scenario_text(std::string_view yaml_text, const std::string& source_name);

/// The paper's mountain scene (scenarios/paper-mountain.yaml, compiled in).
Scenario builtin_paper_mountain();
std::string_view builtin_paper_mountain_yaml();

}  // namespace uavplan
