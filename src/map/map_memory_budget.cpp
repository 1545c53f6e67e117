#include "uavplan/map/map_memory_budget.hpp"

#include <cmath>
#include <string>

#include "uavplan/core/input_error.hpp"

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/lazy_dilated_grid.hpp"
#include "uavplan/map/map_spec.hpp"

namespace uavplan {

namespace {

constexpr double summary_bytes_per_node =
    double(sizeof(double)) * 2.0 / double(HeightGrid::summary_block * HeightGrid::summary_block);
// A grid's node and its share of the block summary (a minimum and a maximum a block).
constexpr double grid_bytes_per_node = double(sizeof(double)) + summary_bytes_per_node;
// A grid filled where read: its block summary, a flag a block and two a tile.
constexpr double lazy_grid_bytes_per_node = summary_bytes_per_node +
                                            1.0 / double(HeightGrid::summary_block * HeightGrid::summary_block) +
                                            2.0 / double(LazyDilatedGrid::tile_nodes * LazyDilatedGrid::tile_nodes);

/// The nodes of the grid HeightGrid(spec.bounds, spec.resolution_m) holds (its constructor's
/// arithmetic), which decides the automatic floor build.
double grid_nodes(const MapSpec& spec) {
  const double columns = std::ceil(spec.bounds.width_m() / spec.resolution_m - 1e-9) + 1.0;
  const double rows = std::ceil(spec.bounds.depth_m() / spec.resolution_m - 1e-9) + 1.0;
  return columns * rows;
}

}  // namespace

bool floor_built_where_read(const MapSpec& spec) {
  return spec.floor_build == FloorBuild::on_demand ||
         (spec.floor_build == FloorBuild::automatic && !(grid_nodes(spec) <= whole_floor_max_nodes));
}

bool ground_sampled_where_read(const MapSpec& spec) { return !spec.elevation && floor_built_where_read(spec); }

double plainest_map_bytes_per_node() { return 3.0 * grid_bytes_per_node; }

double map_grid_bytes(const MapSpec& spec, bool ground_sampled_whole) {
  const bool lazy = floor_built_where_read(spec);
  const bool lazy_ground = !ground_sampled_whole && ground_sampled_where_read(spec);
  const double lazy_or_whole = lazy ? lazy_grid_bytes_per_node : grid_bytes_per_node;
  double per_node = 2.0 * (lazy_ground ? lazy_grid_bytes_per_node : grid_bytes_per_node);  // ground, low ground
  per_node += lazy_or_whole;                                                               // the floor
  if (!spec.threats.empty()) per_node += 2.0 * lazy_or_whole;                              // threat field, fused layer
  if (spec.elevation && &spec.elevation->high_grid() != &spec.elevation->grid()) per_node += grid_bytes_per_node;
  return per_node * HeightGrid::node_count(spec.bounds, spec.resolution_m);
}

double whole_map_grid_bytes(const MapSpec& spec) {
  MapSpec whole = spec;
  whole.floor_build = FloorBuild::whole;
  return map_grid_bytes(whole);
}

void require_whole_map_within_budget(const MapSpec& spec, const std::string& reader, const std::string& file) {
  const double bytes = whole_map_grid_bytes(spec);
  if (bytes <= spec.memory_budget_bytes) return;
  const auto mb = [](double b) { return std::to_string(std::llround(b / 1048576.0)); };
  throw InputError(file, "map.memory_budget_mb",
                   reader + " reads every node of the map, whose grids would then take about " + mb(bytes) +
                       " MB, more than the memory budget of " + mb(spec.memory_budget_bytes) +
                       " MB: raise map.memory_budget_mb, or coarsen map.resolution_m");
}

}  // namespace uavplan
