#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/lazy_dilated_grid.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {

/// Ground already sampled on a regular local-frame grid: an elevation raster resampled to
/// the planning grid (geo/elevation_raster.hpp), with the two envelopes of the raster
/// (docs/real-terrain.md, "Two envelopes of the ground"):
/// - `grid`: the planning ground, from which clearance is measured (the resampling's);
/// - `low_grid`: at or below the raster's samples whatever the resampling, from which the
///   limits measured up from the ground that bound the vehicle from above are measured;
/// - `high_grid`: at or above them whatever the resampling (the grid itself under the
///   conservative resampling, its own grid under the bilinear one), for what must hold
///   above every sample: an above-ground zone ceiling.
/// When its grid is the map's grid the equivalent digital map shares the first two
/// without a copy.
class GridTerrain final : public TerrainSource {
 public:
  /// The planning ground and both envelopes, on the same grid (no high_grid: the planning
  /// ground is the high envelope). `description` says where the heights came from (file,
  /// driver, resampling), for reports.
  GridTerrain(HeightGrid grid, HeightGrid low_grid, std::optional<HeightGrid> high_grid, std::string description);
  /// The same with the low envelope written by `low_filler` a tile at a time where it is
  /// first read (a country's corridor reads a strip of it, often none: only limits measured
  /// up from the ground read it), on the planning ground's grid.
  GridTerrain(HeightGrid grid, std::shared_ptr<const TileFiller> low_filler, std::optional<HeightGrid> high_grid,
              std::string description);
  /// A grid that is the ground itself (exact at its nodes, bilinear between them): both
  /// envelopes are that grid, held once.
  GridTerrain(HeightGrid grid, std::string description);

  double height_m(double x_m, double y_m) const override { return grid_->bilinear(x_m, y_m); }
  /// The low envelope at a point (bilinear between its nodes).
  double low_height_m(double x_m, double y_m) const {
    return lazy_low_ ? lazy_low_->at_point(*grid_, x_m, y_m).bilinear(x_m, y_m) : low_grid_->bilinear(x_m, y_m);
  }
  /// On this grid, the low grid's nodes; on another, each node the lowest low-grid node
  /// within one of its cells and one of this grid's: the target's bilinear interpolant is
  /// then nowhere above the low grid's.
  void sample_low_nodes(HeightGrid& grid) const override;

  const HeightGrid& grid() const noexcept { return *grid_; }
  /// The low envelope, filled everywhere first if it is filled where read.
  const HeightGrid& low_grid() const { return lazy_low_ ? lazy_low_->everywhere(*grid_) : *low_grid_; }
  const HeightGrid& high_grid() const noexcept { return *high_grid_; }
  /// The grids themselves, for maps that share them (their block summaries are built).
  const std::shared_ptr<const HeightGrid>& shared_grid() const noexcept { return grid_; }
  /// Null when the low envelope is filled where read (lazy_low_grid()).
  const std::shared_ptr<const HeightGrid>& shared_low_grid() const noexcept { return low_grid_; }
  /// The low envelope filled where read, for maps that read it so (queries pass grid() as
  /// its field), or null when it was filled whole.
  const LazyDilatedGrid* lazy_low_grid() const noexcept { return lazy_low_.get(); }
  const std::string& description() const noexcept { return description_; }

 private:
  // Made as non-const grids (make_shared<HeightGrid>), held through const: a map that
  // shares them may pass them to writable() (shared_grid.hpp), which copies a shared grid.
  std::shared_ptr<const HeightGrid> grid_;
  std::shared_ptr<const HeightGrid> low_grid_;
  std::shared_ptr<const HeightGrid> high_grid_;
  std::unique_ptr<LazyDilatedGrid> lazy_low_;  ///< instead of low_grid_, when filled where read
  std::string description_;
};

}  // namespace uavplan
