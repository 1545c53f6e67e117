#pragma once
#include <cstddef>

namespace uavplan {

class HeightGrid;

/// Where a grid filled a tile at a time (LazyDilatedGrid) takes its node values when they
/// are not a dilation: a raster's low envelope resampled where a query first reads it
/// (geo/elevation_raster.cpp). The values of a node must not depend on which tiles were
/// filled before, so that a grid filled piecewise equals one filled whole.
class TileFiller {
 public:
  virtual ~TileFiller() = default;
  /// Writes nodes [i0, i1] x [j0, j1] of `out` with HeightGrid::set_keeping_summary.
  /// Called under the lazy grid's lock, possibly from several threads in turn.
  virtual void fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const = 0;
};

}  // namespace uavplan
