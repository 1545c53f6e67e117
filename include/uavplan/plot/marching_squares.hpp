#pragma once
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/height_grid.hpp"

namespace uavplan::plot {

/// One piece of an iso-line, in the grid's local-frame metres.
struct ContourSegment {
  Vec2 a;
  Vec2 b;
};

/// The iso-line value == level of a gridded field by marching squares, linear along cell
/// edges; saddle cells are resolved by the cell-centre average. Segments are unordered.
std::vector<ContourSegment> contour_segments(const HeightGrid& field, double level);

}  // namespace uavplan::plot
