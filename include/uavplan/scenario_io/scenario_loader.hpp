#pragma once
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

/// What the loader lets a scenario ask for. The map's own bound is the memory of its grids
/// (map.memory_budget_mb, map_memory_budget.hpp); a caller with less memory or time (a
/// fuzzer, a service loading untrusted files) can bound its nodes too, and a larger map is
/// then refused with the same InputError at map.resolution_m.
struct ScenarioLimits {
  /// Nodes of the map grid (bounds / resolution_m), checked before anything is built; no
  /// bound but the memory budget by default.
  double max_grid_nodes = std::numeric_limits<double>::infinity();
  /// Values (mappings, lists and scalars) of the YAML document, counted in a streaming
  /// pass before the tree is built: yaml-cpp's tree costs about 0.5 KB a value, so this
  /// bounds the loader's memory whatever the file holds (docs/performance.md, "Memory per
  /// building and per zone"). The default admits the 200,000 buildings of the format's
  /// limit with footprints of 8 vertices.
  std::size_t max_yaml_values = default_max_yaml_values;
  static constexpr std::size_t default_max_yaml_values = 8'000'000;
};

/// Reads a YAML scenario file (docs/scenario-format.md). Every problem, from a YAML
/// syntax error to a start inside terrain, throws InputError naming the file, the field
/// (dotted path, e.g. "map.peaks[2].height_m") and the reason.
Scenario load_scenario_file(const std::filesystem::path& path);
/// Same, from text; source_name is used in messages and relative file names (an elevation
/// raster, airspace files) start at base_dir.
Scenario load_scenario_text(std::string_view yaml_text, const std::string& source_name,
                            const std::filesystem::path& base_dir = std::filesystem::current_path(),
                            const ScenarioLimits& limits = {});

/// The scenario's text as a copy elsewhere (a run directory's scenario.yaml) must say it:
/// when the scenario names files by relative paths, a file_base_dir line pointing at the
/// original's directory is appended, so the copy still finds them.
std::string relocatable_scenario_text(std::string_view text, const Scenario& scenario);

/// The paper's mountain scene (scenarios/paper-mountain.yaml, compiled in).
Scenario builtin_paper_mountain();
std::string_view builtin_paper_mountain_yaml();
/// The paper's city (scenarios/paper-urban.yaml, compiled in).
std::string_view builtin_paper_urban_yaml();
/// The compiled-in scenes by name ("paper-mountain", "paper-urban"), for programs that do
/// not ship the scenarios/ folder (the Python package); InputError names the valid ones.
std::vector<std::string> builtin_scenario_names();
std::string_view builtin_scenario_yaml(std::string_view name);
Scenario builtin_scenario(std::string_view name);

}  // namespace uavplan
