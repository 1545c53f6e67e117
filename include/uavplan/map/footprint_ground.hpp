#pragma once
#include <cstddef>
#include <span>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

class TerrainSource;

/// The highest ground found under a footprint, and where it was found.
struct FootprintGround {
  double height_m = 0.0;      ///< above the datum
  Vec2 where = Vec2::Zero();  ///< local metres
};

/// Grid nodes a footprint is sampled at, at most: beyond it highest_ground_under takes
/// every k-th grid line (k a power of two), so that one mistyped footprint the size of the
/// map costs a few milliseconds, not seconds.
inline constexpr double max_footprint_grid_samples = 65536.0;

/// The highest ground under a footprint (a simple ring in local metres, open or closed), as
/// `ground` gives it at every vertex, where an edge crosses a line of the grid and at every
/// grid node inside the footprint (boundary included). The grid is the map's: nodes at
/// grid_bounds' lower corner plus multiples of spacing_m, within grid_bounds; vertices are
/// sampled wherever they are. Between samples the ground can rise higher by what its slope
/// gives over less than a cell. Used to resolve roofs given above the ground and to find
/// roofs that lie under it.
FootprintGround highest_ground_under(std::span<const Vec2> footprint, const TerrainSource& ground,
                                     const MapBounds& grid_bounds, double spacing_m);

}  // namespace uavplan
