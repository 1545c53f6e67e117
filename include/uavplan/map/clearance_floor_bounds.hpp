#pragma once
#include <cstddef>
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
void clearance_floor_lower_bounds(const EquivalentDigitalMap& map, double x0_m, double y0_m, double cell_m,
                                  std::size_t columns, std::size_t rows, std::span<double> out);

}  // namespace uavplan
