#pragma once

#include "uavplan/map/map_bounds.hpp"

namespace uavplan {

class HeightGrid;

/// Where the natural ground height comes from: analytic layers (eqs. 8-9) today, a DEM
/// raster through GDAL later. The equivalent digital map samples a source once into its
/// grid, so planners never see which source it was.
class TerrainSource {
 public:
  virtual ~TerrainSource() = default;
  /// Ground height above the datum at a local-frame position, metres.
  virtual double height_m(double x_m, double y_m) const = 0;
  /// height_m at every node of the grid. A source may do it faster than node by node
  /// (the analytic terrain reuses what depends on the row or the column alone), but the
  /// values must be exactly those of height_m.
  virtual void sample_nodes(HeightGrid& grid) const;
};

}  // namespace uavplan
