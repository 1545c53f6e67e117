#pragma once
#include <string>
#include <utility>

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {

/// Ground already sampled on a regular local-frame grid: an elevation raster resampled to
/// the planning grid (io/elevation_raster.hpp). When its grid is the map's grid the
/// equivalent digital map copies the nodes exactly.
class GridTerrain final : public TerrainSource {
 public:
  /// `description` says where the heights came from (file, driver, resampling), for
  /// reports.
  GridTerrain(HeightGrid grid, std::string description)
      : grid_(std::move(grid)), description_(std::move(description)) {}

  double height_m(double x_m, double y_m) const override { return grid_.bilinear(x_m, y_m); }
  const HeightGrid& grid() const noexcept { return grid_; }
  const std::string& description() const noexcept { return description_; }

 private:
  HeightGrid grid_;
  std::string description_;
};

}  // namespace uavplan
