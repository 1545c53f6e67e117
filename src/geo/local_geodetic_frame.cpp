#include "uavplan/geo/local_geodetic_frame.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstdio>

#include "uavplan/core/input_error.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

namespace {

// Steps along the origin's up axis to the ellipsoid: the height error shrinks by about
// (distance / Earth radius)^2 per step, so two or three steps reach 1e-9 m even 100 km
// out; the cap only guards against a non-finite input.
constexpr int max_iterations = 8;
constexpr double height_tolerance_m = 1e-9;

void check_origin(const GeoOrigin& o) {
  if (!std::isfinite(o.latitude_deg) || o.latitude_deg < -90.0 || o.latitude_deg > 90.0)
    throw InputError("", "origin.latitude_deg", "must be a finite latitude in [-90, 90] degrees");
  if (!std::isfinite(o.longitude_deg) || o.longitude_deg < -180.0 || o.longitude_deg > 180.0)
    throw InputError("", "origin.longitude_deg", "must be a finite longitude in [-180, 180] degrees");
  if (!std::isfinite(o.altitude_m)) throw InputError("", "origin.altitude_m", "must be a finite altitude in metres");
}

}  // namespace

GeoOrigin default_geo_origin() noexcept { return GeoOrigin{47.397742, 8.545594, 488.0}; }

GeoOrigin origin_or_default(const Scenario& scenario) noexcept {
  return scenario.origin ? *scenario.origin : default_geo_origin();
}

struct LocalGeodeticFrame::Impl {
  // At height 0 on the ellipsoid: the horizontal frame is the ellipsoidal orthographic
  // projection, whatever the origin's altitude.
  GeographicLib::LocalCartesian tangent_plane;
};

LocalGeodeticFrame::LocalGeodeticFrame(const GeoOrigin& origin) : origin_(origin) {
  check_origin(origin);
  impl_ = std::make_unique<Impl>(Impl{GeographicLib::LocalCartesian(origin.latitude_deg, origin.longitude_deg, 0.0)});
}

LocalGeodeticFrame::~LocalGeodeticFrame() = default;
LocalGeodeticFrame::LocalGeodeticFrame(const LocalGeodeticFrame& other)
    : origin_(other.origin_), impl_(std::make_unique<Impl>(*other.impl_)) {}
LocalGeodeticFrame& LocalGeodeticFrame::operator=(const LocalGeodeticFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}
LocalGeodeticFrame::LocalGeodeticFrame(LocalGeodeticFrame&&) noexcept = default;
LocalGeodeticFrame& LocalGeodeticFrame::operator=(LocalGeodeticFrame&&) noexcept = default;

GeodeticPoint LocalGeodeticFrame::to_geodetic(const Vec3& local) const {
  // Find the point on the ellipsoid whose tangent-plane east/north are (x, y): move
  // along the origin's up axis until the ellipsoidal height is zero.
  const double x = local.x();
  const double y = local.y();
  double up = -(x * x + y * y) / (2.0 * GeographicLib::Constants::WGS84_a());
  double lat = 0.0, lon = 0.0, h = 0.0;
  for (int k = 0; k < max_iterations; ++k) {
    impl_->tangent_plane.Reverse(x, y, up, lat, lon, h);
    if (std::abs(h) < height_tolerance_m) break;
    up -= h;
  }
  return GeodeticPoint{lat, lon, origin_.altitude_m + local.z()};
}

Vec3 LocalGeodeticFrame::to_local(const GeodeticPoint& g) const {
  double x = 0.0, y = 0.0, up = 0.0;
  impl_->tangent_plane.Forward(g.latitude_deg, g.longitude_deg, 0.0, x, y, up);
  return Vec3(x, y, g.altitude_m - origin_.altitude_m);
}

std::string LocalGeodeticFrame::proj_string() const {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "+proj=ortho +lat_0=%.12g +lon_0=%.12g +x_0=0 +y_0=0 +ellps=WGS84 +units=m "
                "+no_defs +type=crs",
                origin_.latitude_deg, origin_.longitude_deg);
  return buffer;
}

}  // namespace uavplan
