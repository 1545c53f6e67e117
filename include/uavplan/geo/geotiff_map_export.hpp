#pragma once
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>

#include "uavplan/core/geo_origin.hpp"
#include "uavplan/core/stop_token.hpp"

namespace uavplan {

class EquivalentDigitalMap;

/// Band order of the map GeoTIFF (1-based, as GDAL numbers bands).
enum class MapBand : int {
  /// Equivalent height of eq. 12, max(terrain, peaks, threat field, buildings): what the
  /// planners keep h_min above. MapQuery::obstacle_height_m at the pixel centre.
  FusedHeight = 1,
  /// Natural ground alone (terrain and peaks): ground_height_m at the pixel centre.
  Terrain = 2,
  /// Sum of the threat fields (eq. 11), metres: threat_height_m at the pixel centre.
  ThreatHeight = 3,
  /// Combined threat probability in [0, 1] (altitude-independent, see threat.hpp).
  ThreatProbability = 4,
  /// 1 where a no-fly zone's footprint covers the pixel centre (any altitude band), else 0.
  NoFlyMask = 5,
  /// The configuration-space floor (SPEC §4.1): the equivalent height dilated by the map's
  /// lateral margin, buildings grown by it. MapQuery::clearance_floor_m; equal to band 1
  /// when the margin is 0. Bands 1-5 stay physical, so others can check a path against
  /// the real obstacles.
  ClearanceFloor = 6,
};
inline constexpr int map_band_count = 6;

/// Pixel grid of the export. Pixel centres are at x_min + i * s (east) and, from the top
/// row down, y_top - j * s; with the default s = the map's resolution they are exactly
/// the map's grid nodes, so bands 2 and 3 are the grid values themselves.
struct GeoTiffMapLayout {
  std::size_t columns = 0;
  std::size_t rows = 0;
  double pixel_size_m = 0.0;
  /// Centre of column 0 and of row 0 (the northernmost row).
  double x_first_centre_m = 0.0;
  double y_top_centre_m = 0.0;

  double centre_x_m(std::size_t column) const noexcept { return x_first_centre_m + double(column) * pixel_size_m; }
  double centre_y_m(std::size_t row) const noexcept { return y_top_centre_m - double(row) * pixel_size_m; }
  /// GDAL geotransform: north-up, metres of the local frame.
  std::array<double, 6> geotransform() const noexcept {
    return {x_first_centre_m - 0.5 * pixel_size_m, pixel_size_m, 0.0,
            y_top_centre_m + 0.5 * pixel_size_m,   0.0,          -pixel_size_m};
  }
};

struct GeoTiffMapOptions {
  /// Pixel size in metres; default: the map's grid resolution.
  std::optional<double> pixel_size_m;
  /// Polled before every row of every band (a fine map takes minutes): a stop request ends
  /// the write with nothing at the path and no temporary left.
  StopToken stop{};
};

GeoTiffMapLayout geotiff_map_layout(const EquivalentDigitalMap& map, const GeoTiffMapOptions& options = {});

/// Writes the map as a Float32 GeoTIFF with map_band_count bands (MapBand), heights in
/// metres above the map's datum (local z; add the origin altitude, stored in the
/// metadata, for AMSL). The CRS is the local frame's: the ellipsoidal orthographic
/// projection centred at the origin (LocalGeodeticFrame::proj_string), so pixel
/// coordinates are local x, y metres. Written to a temporary file and renamed; throws
/// InputError for a bad pixel size (field "pixel_size_m") and for a failed write (the
/// path, field "path", with GDAL's reason), leaving no temporary file.
/// Returns false, having written nothing, when options.stop asked to stop.
bool write_geotiff_map(const std::filesystem::path& path, const EquivalentDigitalMap& map, const GeoOrigin& origin,
                       const GeoTiffMapOptions& options = {});

}  // namespace uavplan
