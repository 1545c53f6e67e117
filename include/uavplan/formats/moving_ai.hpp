#pragma once
// Readers for the Moving AI pathfinding benchmarks: 3D voxel maps (.3dmap) and their
// problems (.3dscen), and 2D grid maps (.map) and problems (.scen). Formats are described
// in shared/data/SOURCES.md and docs/grid-astar.md. Every malformed input throws
// InputError(file, "line N", reason); CRLF line endings and a missing final newline are
// accepted.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/map/voxel_map.hpp"
#include "uavplan/search/lattice26.hpp"

namespace uavplan {

/// One line of a .3dscen file.
struct VoxelBenchmarkProblem {
  LatticeCell start;
  LatticeCell goal;
  double optimal_length = 0.0;
  double heuristic_ratio = 0.0;
  std::size_t line = 0;  ///< 1-based line in the file, for messages
};

struct VoxelScenarioFile {
  std::string map_name;  ///< line 2, e.g. "Simple.3dmap"
  std::vector<VoxelBenchmarkProblem> problems;
};

/// `voxel X Y Z`, then one `x y z` line per blocked voxel.
VoxelMap parse_voxel_map(std::string_view text, const std::string& source);
VoxelMap read_voxel_map(const std::filesystem::path& path);

/// `version 1`, the map name, then `sx sy sz gx gy gz optimal_length heuristic_ratio`.
VoxelScenarioFile parse_voxel_scenarios(std::string_view text, const std::string& source);
VoxelScenarioFile read_voxel_scenarios(const std::filesystem::path& path);

/// Throws InputError (naming the problem's line) when a start or goal lies outside the map
/// or in a blocked voxel.
void check_problems_fit_map(const VoxelScenarioFile& scenarios, const VoxelMap& map, const std::string& source);

/// One line of a 2D .scen file.
struct GridBenchmarkProblem {
  int bucket = 0;
  std::string map_path;
  std::int32_t map_width = 0;
  std::int32_t map_height = 0;
  LatticeCell start;  ///< z = 0
  LatticeCell goal;
  double optimal_length = 0.0;
  std::size_t line = 0;
};

/// A 2D octile map as a voxel map with Z = 1: x is the column, y the row (row 0 = the
/// first map row). `.`, `G` and `S` are passable; `@`, `O`, `T` and `W` are blocked (water
/// cannot be entered from normal terrain, so a search from land never crosses it).
VoxelMap parse_grid_map_2d(std::string_view text, const std::string& source);
VoxelMap read_grid_map_2d(const std::filesystem::path& path);

/// `version 1`, then `bucket map width height sx sy gx gy optimal` per line.
std::vector<GridBenchmarkProblem> parse_grid_scenarios_2d(std::string_view text, const std::string& source);
std::vector<GridBenchmarkProblem> read_grid_scenarios_2d(const std::filesystem::path& path);

}  // namespace uavplan
