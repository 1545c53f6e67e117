#pragma once
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/grid_terrain.hpp"

namespace uavplan {

class LocalGeodeticFrame;

/// How raster samples become planning-grid heights (the planning ground, from which
/// clearance is measured). The low ground, from which the limits that bound the vehicle
/// from above are measured, is the same whatever this says: each node the lowest sample
/// within one grid cell of it plus one pixel (docs/real-terrain.md, "Two envelopes").
enum class ElevationResampling {
  /// Each node takes the highest sample within one grid cell of it (plus one raster
  /// pixel), so the planning map's bilinear ground is nowhere below the raster's own
  /// bilinear surface: clearance certified on the map holds over the raster.
  Conservative,
  /// Each node takes the raster's bilinear value at its position: closest to the data,
  /// but a peak between nodes is flattened when the grid is coarser than the raster.
  Bilinear,
};

/// What to do with nodata samples (SRTM voids) near the flight area.
enum class ElevationVoids {
  Refuse,       ///< an InputError naming the file and where the first void is
  FillFromRim,  ///< each void region takes the height of the highest valid sample around it
};

/// One elevation raster as a scenario names it (docs/real-terrain.md).
struct ElevationRequest {
  std::filesystem::path file;
  ElevationResampling resampling = ElevationResampling::Conservative;
  ElevationVoids voids = ElevationVoids::Refuse;
  /// The low envelope resampled a tile at a time where it is first read (the same values
  /// as resampled whole; a plan under ceilings above the datum reads little of it), or
  /// whole with the planning ground.
  bool low_on_demand = true;
  /// The scenario file and field named in errors.
  std::string scenario_file;
  std::string field = "map.elevation";
};

/// Largest raster window read for one map, in samples (4 bytes each).
inline constexpr double max_elevation_window_samples = 1.0e8;

/// Reads any raster GDAL opens (SRTM .hgt, GeoTIFF, a VRT mosaic, any CRS with a
/// geotransform) and resamples it onto the planning grid (bounds, spacing) of the local
/// frame: each node's position goes local -> WGS84 (frame) -> the raster's CRS (OGR) ->
/// pixel. Heights are the raster's values (scale, offset and feet applied) minus the
/// frame origin's altitude, so z stays "above the map's datum". Throws InputError naming
/// the file and the reason: unreadable, no CRS or geotransform, area outside the raster,
/// voids under the Refuse rule, a window beyond max_elevation_window_samples.
/// The GridTerrain holds the raster on that grid: `grid()` the planning ground (the
/// resampling's), `low_grid()` and `high_grid()` its two envelopes (each node the lowest
/// and the highest sample within one cell of it plus one pixel).
std::shared_ptr<const GridTerrain> load_elevation(const ElevationRequest& request, const LocalGeodeticFrame& frame,
                                                  const MapBounds& bounds, double spacing_m);

/// The raster's own bilinear surface at local positions (its four samples around each),
/// metres above the map's datum as load_elevation's heights: what the data says there,
/// not resampled. NaN where a sample is a void or the point is off the raster. Opens the
/// file again: meant for a few points (the loader's notes on heights above ground).
std::vector<double> raster_heights_at(const ElevationRequest& request, const LocalGeodeticFrame& frame,
                                      std::span<const Vec2> points);

}  // namespace uavplan
