#pragma once
#include <cstddef>
#include <limits>
#include <span>

#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {

/// Lower bounds of map.clearance_floor_m over the closed cells of a raster: cell (i, j) is
/// [x0 + i cell, x0 + (i+1) cell] x [y0 + j cell, y0 + (j+1) cell], written to
/// out[j * columns + i]. A bound may be below the true minimum, never above it, so a
/// search may use it to prove that no point of a column can be flown: the floor grid's
/// nodes of every bilinear patch a cell meets, raised to a building's roof where the
/// building's footprint (convex ones only) grown by the lateral margin covers the whole
/// cell. -infinity where the grid holds NaN. Does nothing unless out holds columns x rows.
///
/// A caller that only asks whether a bound is above `only_above_m` (a search ruling out
/// columns under a ceiling) may say so: a cell whose floor nodes are provably at most that
/// high (EquivalentDigitalMap::floor_node_upper_bound_m) then gets -infinity, a bound
/// still, without the floor being dilated there, and every other cell the value it would
/// get without the threshold. A bound is then above only_above_m exactly where it would be
/// without it, so a search answers the same on a floor dilated where it is read
/// (FloorBuild::on_demand) as on a whole one.
void clearance_floor_lower_bounds(const EquivalentDigitalMap& map, double x0_m, double y0_m, double cell_m,
                                  std::size_t columns, std::size_t rows, std::span<double> out,
                                  double only_above_m = -std::numeric_limits<double>::infinity());

}  // namespace uavplan
