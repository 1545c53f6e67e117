#pragma once

#include "uavplan/core/map_bounds.hpp"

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
  /// The planning grid's node values. This default takes height_m at every node: exact at
  /// the nodes and bilinear between them, right for a source that is itself a grid no
  /// coarser than the planning grid (a raster resampled onto it, conservatively or not:
  /// real-terrain.md). A source with features narrower than a cell, or crests between
  /// nodes, overrides it with values whose bilinear interpolant is at or above height_m
  /// over every cell (the analytic terrain does; cell_raises.hpp).
  virtual void sample_nodes(HeightGrid& grid) const;
  /// The low envelope's node values: a grid whose bilinear interpolant is at or below
  /// height_m over every cell, for the limits measured up from the ground that bound the
  /// vehicle from above (an above-ground ceiling; docs/real-terrain.md, "Two envelopes of
  /// the ground"). This default takes height_m at every node, as sample_nodes does, and is
  /// as exact as it; the analytic terrain lowers its nodes by its cell bounds, a raster
  /// resampled onto the grid takes the lowest sample within a cell of each node.
  virtual void sample_low_nodes(HeightGrid& grid) const;
};

}  // namespace uavplan
