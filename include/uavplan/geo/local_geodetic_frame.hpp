#pragma once
#include <memory>
#include <string>

#include "uavplan/core/geo_origin.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

struct Scenario;

/// WGS84 position: degrees and metres. altitude_m is the altitude of the map's datum
/// reference (taken as above mean sea level, as missions and KML expect).
struct GeodeticPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

/// Used when a scenario has no geographic origin: PX4 SITL's default home (Zurich),
/// the same place as the MAVSDK sample missions, so exports load straight into a
/// simulator. docs/exports.md documents it.
GeoOrigin default_geo_origin() noexcept;

/// The scenario's origin, or default_geo_origin() when it has none.
GeoOrigin origin_or_default(const Scenario& scenario) noexcept;

/// Conversion between the local frame (x east, y north, z up, metres; SPEC §2) and WGS84.
///
/// Horizontally the frame is the tangent plane at the origin: (x, y) are the east and
/// north components, in GeographicLib::LocalCartesian at (lat0, lon0, h = 0), of the
/// point (lat, lon) on the ellipsoid. This is exactly the ellipsoidal orthographic
/// projection centred at the origin (PROJ "+proj=ortho", EPSG method 9840), which is the
/// CRS the GeoTIFF map export declares. Vertically z is altitude above the map's datum,
/// as terrain heights are, so altitude = origin altitude + z: the tangent plane's drop
/// below the curved Earth (about 125 m at 40 km) is deliberately not added to the
/// waypoints, which would otherwise disagree with the terrain they clear.
class LocalGeodeticFrame {
 public:
  explicit LocalGeodeticFrame(const GeoOrigin& origin);
  ~LocalGeodeticFrame();
  LocalGeodeticFrame(const LocalGeodeticFrame&);
  LocalGeodeticFrame& operator=(const LocalGeodeticFrame&);
  LocalGeodeticFrame(LocalGeodeticFrame&&) noexcept;
  LocalGeodeticFrame& operator=(LocalGeodeticFrame&&) noexcept;

  const GeoOrigin& origin() const noexcept { return origin_; }

  GeodeticPoint to_geodetic(const Vec3& local) const;
  Vec3 to_local(const GeodeticPoint& geodetic) const;

  /// PROJ string of the horizontal CRS of the local frame (metres east/north).
  std::string proj_string() const;

 private:
  GeoOrigin origin_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavplan
