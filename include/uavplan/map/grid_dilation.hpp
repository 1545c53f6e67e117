#pragma once
#include <cstddef>
#include <memory>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/height_grid.hpp"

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

/// The dilation of dilate_height_grid by one radius, for grids of one spacing, a range of
/// nodes at a time (LazyDilatedGrid fills a tile per call); the stencil is built once.
/// Copies share it.
class GridDilator {
 public:
  GridDilator() = default;  ///< the identity
  GridDilator(double radius_m, double spacing_m);
  /// The box within which a node's dilation can depend on the field inside `box`.
  MapBounds reach(const MapBounds& box) const;
  /// Writes the dilation of `field`'s nodes [i0, i1] x [j0, j1] into the same nodes of
  /// `out` (a grid of the field's shape), the same values dilate_height_grid gives there,
  /// with HeightGrid::set_keeping_summary: keeping out's summary is the caller's work.
  void dilate(const HeightGrid& field, std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1,
              HeightGrid& out) const;

 private:
  struct Stencil;
  std::shared_ptr<const Stencil> stencil_;  ///< null: radius <= 0
};

}  // namespace uavplan
