#pragma once
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/map_bounds.hpp"

namespace uavplan {

/// Sides of the polygon that stands in for the disc of a dilation: the circumscribed
/// regular polygon, at most 1 / cos(pi / 16) - 1 = 2 % wider than the disc.
inline constexpr int dilation_polygon_sides = 16;

/// Configuration-space inflation of a height field (SPEC §4.1, lateral clearance): node
/// (i, j) of the result holds the largest bilinear height of `field` within radius_m of
/// it horizontally, over the circumscribed 16-gon. That maximum is exact: a bilinear
/// patch has no interior maximum (its Hessian is indefinite), so it lies at a node inside
/// the polygon or on one of its edges, where HeightGrid::max_on_piece is exact. Between
/// nodes the result is bilinear like every grid (docs/safety.md states what that means).
/// radius_m <= 0 returns the field unchanged.
HeightGrid dilate_height_grid(const HeightGrid& field, double radius_m);

/// Recomputes, in `dilated` (a grid of the same shape), the nodes whose polygon reaches
/// into `box` of `field`: after the field changed inside box.
void dilate_height_grid_region(const HeightGrid& field, double radius_m, const MapBounds& box,
                               HeightGrid& dilated);

}  // namespace uavplan
