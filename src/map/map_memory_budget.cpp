#include "uavplan/map/map_memory_budget.hpp"

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/map_spec.hpp"

namespace uavplan {

namespace {

// A grid's node and its share of the block summary (a minimum and a maximum a block).
constexpr double grid_bytes_per_node =
    double(sizeof(double)) * (1.0 + 2.0 / double(HeightGrid::summary_block * HeightGrid::summary_block));

}  // namespace

double plainest_map_bytes_per_node() { return 3.0 * grid_bytes_per_node; }

double map_grid_bytes(const MapSpec& spec) {
  double grids = 3.0;                       // ground, low ground, floor
  if (!spec.threats.empty()) grids += 2.0;  // threat field, fused layer
  if (spec.elevation && &spec.elevation->high_grid() != &spec.elevation->grid()) grids += 1.0;
  return grids * grid_bytes_per_node * HeightGrid::node_count(spec.bounds, spec.resolution_m);
}

}  // namespace uavplan
