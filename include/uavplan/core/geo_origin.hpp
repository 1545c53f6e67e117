#pragma once

namespace uavplan {

/// WGS84 geodetic position of the local frame's origin (x = y = 0, z = 0 is this
/// altitude). Exporters convert local coordinates through a local tangent plane here.
struct GeoOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

}  // namespace uavplan
