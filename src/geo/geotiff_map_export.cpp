#include "uavplan/geo/geotiff_map_export.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/test_hooks.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "gdal_library.hpp"

namespace uavplan {

namespace {

using io_detail::GdalApi;
using io_detail::GdalDataset;

// Same node count rule as HeightGrid: one past the far edge when the extent is not a
// whole number of pixels, so the raster covers the whole map.
double pixel_count(double extent_m, double pixel_m) { return std::ceil(extent_m / pixel_m - 1e-9) + 1.0; }

const char* band_name(int band) {
  switch (static_cast<MapBand>(band)) {
    case MapBand::FusedHeight: return "fused_height_m";
    case MapBand::Terrain: return "terrain_height_m";
    case MapBand::ThreatHeight: return "threat_height_m";
    case MapBand::ThreatProbability: return "threat_probability";
    case MapBand::NoFlyMask: return "no_fly_mask";
    case MapBand::ClearanceFloor: return "clearance_floor_m";
  }
  return "";
}

float band_value(const EquivalentDigitalMap& map, int band, double x, double y) {
  switch (static_cast<MapBand>(band)) {
    case MapBand::FusedHeight: return static_cast<float>(map.obstacle_height_m(x, y));
    case MapBand::Terrain: return static_cast<float>(map.ground_height_m(x, y));
    case MapBand::ThreatHeight: return static_cast<float>(map.threat_height_m(x, y));
    case MapBand::ThreatProbability:
      return static_cast<float>(map.threat_probability(Vec3(x, y, map.obstacle_height_m(x, y))));
    case MapBand::NoFlyMask:
      for (const auto& zone : map.spec().no_fly_zones)
        if (zone.contains_horizontal(Vec2(x, y))) return 1.0f;
      return 0.0f;
    case MapBand::ClearanceFloor: return static_cast<float>(map.clearance_floor_m(x, y));
  }
  return 0.0f;
}

/// False when a stop was requested before the raster was complete.
bool fill(const GdalApi& gdal, GDALDatasetH ds, const EquivalentDigitalMap& map, const GeoTiffMapLayout& layout,
          const StopToken& stop) {
  std::vector<float> row_values(layout.columns);
  for (int band = 1; band <= map_band_count; ++band) {
    const GDALRasterBandH raster = gdal.GDALGetRasterBand(ds, band);
    gdal.GDALSetDescription(raster, band_name(band));
    if (band <= static_cast<int>(MapBand::ThreatHeight) || band == static_cast<int>(MapBand::ClearanceFloor))
      gdal.GDALSetRasterUnitType(raster, "m");
    for (std::size_t row = 0; row < layout.rows; ++row) {
      if (row > 0) test_hooks::under_way(test_hooks::Phase::MapWrite, stop);
      if (stop.stop_requested()) return false;
      const double y = layout.centre_y_m(row);
      for (std::size_t col = 0; col < layout.columns; ++col)
        row_values[col] = band_value(map, band, layout.centre_x_m(col), y);
      if (gdal.GDALRasterIO(raster, GF_Write, 0, static_cast<int>(row), static_cast<int>(layout.columns), 1,
                            row_values.data(), static_cast<int>(layout.columns), 1, GDT_Float32, 0, 0) != CE_None)
        throw std::runtime_error(std::string("writing band failed: ") + gdal.CPLGetLastErrorMsg());
    }
  }
  return true;
}

void georeference(const GdalApi& gdal, GDALDatasetH ds, const GeoTiffMapLayout& layout, const GeoOrigin& origin) {
  std::array<double, 6> transform = layout.geotransform();
  gdal.GDALSetGeoTransform(ds, transform.data());
  const LocalGeodeticFrame frame(origin);
  const std::unique_ptr<std::remove_pointer_t<OGRSpatialReferenceH>, decltype(gdal.OSRRelease)> srs(
      gdal.OSRNewSpatialReference(nullptr), gdal.OSRRelease);
  if (gdal.OSRImportFromProj4(srs.get(), frame.proj_string().c_str()) != OGRERR_NONE)
    throw std::runtime_error("cannot build the local frame's CRS");
  gdal.OSRSetProjCS(srs.get(), "uavplan local frame (orthographic at the origin)");
  if (gdal.GDALSetSpatialRef(ds, srs.get()) != CE_None)
    throw std::runtime_error(std::string("cannot set the CRS: ") + gdal.CPLGetLastErrorMsg());
  char value[64];
  std::snprintf(value, sizeof value, "%.12g", origin.latitude_deg);
  gdal.GDALSetMetadataItem(ds, "UAVPLAN_ORIGIN_LATITUDE_DEG", value, nullptr);
  std::snprintf(value, sizeof value, "%.12g", origin.longitude_deg);
  gdal.GDALSetMetadataItem(ds, "UAVPLAN_ORIGIN_LONGITUDE_DEG", value, nullptr);
  std::snprintf(value, sizeof value, "%.12g", origin.altitude_m);
  gdal.GDALSetMetadataItem(ds, "UAVPLAN_ORIGIN_ALTITUDE_M", value, nullptr);
  gdal.GDALSetMetadataItem(ds, "UAVPLAN_VERTICAL_REFERENCE",
                           "metres above the map datum (local z); AMSL = value + UAVPLAN_ORIGIN_ALTITUDE_M", nullptr);
  gdal.GDALSetMetadataItem(ds, "AREA_OR_POINT", "Area", nullptr);
}

}  // namespace

GeoTiffMapLayout geotiff_map_layout(const EquivalentDigitalMap& map, const GeoTiffMapOptions& options) {
  const double s = options.pixel_size_m.value_or(map.resolution_m());
  if (!std::isfinite(s) || s <= 0.0)
    throw InputError("", "pixel_size_m", "the pixel size must be a positive number of metres");
  const MapBounds& b = map.bounds();
  GeoTiffMapLayout layout;
  layout.pixel_size_m = s;
  // Counted in floating point and checked before the cast: a tiny pixel would overflow
  // size_t, a huge one would give a 1 x 1 raster far outside the map.
  const double columns = pixel_count(b.width_m(), s);
  const double rows = pixel_count(b.depth_m(), s);
  // As many pixels as the map's own budget admits nodes (map_memory_budget.hpp).
  if (!(columns * rows <= map.spec().memory_budget_bytes / plainest_map_bytes_per_node()))
    throw InputError("", "pixel_size_m", "the pixel size gives more pixels than a map grid may hold");
  if (s > std::max(b.width_m(), b.depth_m()))
    throw InputError("", "pixel_size_m", "the pixel size is larger than the map");
  layout.columns = static_cast<std::size_t>(columns);
  layout.rows = static_cast<std::size_t>(rows);
  layout.x_first_centre_m = b.x_min_m;
  layout.y_top_centre_m = b.y_min_m + double(layout.rows - 1) * s;
  return layout;
}

bool write_geotiff_map(const std::filesystem::path& path, const EquivalentDigitalMap& map, const GeoOrigin& origin,
                       const GeoTiffMapOptions& options) {
  const GeoTiffMapLayout layout = geotiff_map_layout(map, options);
  const GdalApi& gdal = io_detail::gdal_api(path.string(), "path");
  gdal.GDALAllRegister();
  const GDALDriverH driver = gdal.GDALGetDriverByName("GTiff");
  if (driver == nullptr) throw std::runtime_error(path.string() + ": GDAL has no GTiff driver");

  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  // GDAL would print its own "ERROR n:" line besides ours; keep its messages for ours only.
  gdal.CPLPushErrorHandler(gdal.CPLQuietErrorHandler);
  struct PopHandler {
    const GdalApi& gdal;
    ~PopHandler() { gdal.CPLPopErrorHandler(); }
  } pop_handler{gdal};
  try {
    const char* create_options[] = {"COMPRESS=DEFLATE", "PREDICTOR=3", nullptr};
    gdal.CPLErrorReset();
    bool complete = false;
    {
      const GdalDataset ds(
          gdal, gdal.GDALCreate(driver, tmp.c_str(), static_cast<int>(layout.columns), static_cast<int>(layout.rows),
                                map_band_count, GDT_Float32, const_cast<char**>(create_options)));
      if (!ds.get()) throw std::runtime_error(std::string("cannot create: ") + gdal.CPLGetLastErrorMsg());
      georeference(gdal, ds.get(), layout, origin);
      complete = fill(gdal, ds.get(), map, layout, options.stop);
      if (complete) gdal.GDALFlushCache(ds.get());
    }
    if (!complete) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      return false;
    }
    if (gdal.CPLGetLastErrorType() == CE_Failure || gdal.CPLGetLastErrorType() == CE_Fatal)
      throw std::runtime_error(gdal.CPLGetLastErrorMsg());
    std::filesystem::rename(tmp, path);
    return true;
  } catch (const InputError&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    // The output path is the user's input: report it like any bad input (exit 2).
    throw InputError(path.string(), "path", std::string("cannot write the GeoTIFF: ") + e.what());
  }
}

}  // namespace uavplan
