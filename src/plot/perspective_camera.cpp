#include "uavplan/plot/perspective_camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace uavplan::plot {

PerspectiveCamera::PerspectiveCamera(const MapBounds& bounds, double z_low_m, double z_high_m, const CameraSetup& setup,
                                     double viewport_x, double viewport_y, double viewport_width,
                                     double viewport_height)
    : centre_m_(0.5 * (bounds.x_min_m + bounds.x_max_m), 0.5 * (bounds.y_min_m + bounds.y_max_m)),
      half_extent_m_(0.5 * std::max(bounds.width_m(), bounds.depth_m())),
      z_low_m_(z_low_m) {
  if (!(half_extent_m_ > 0.0)) half_extent_m_ = 1.0;
  const double z_span = std::max(z_high_m - z_low_m, 1e-9);
  exaggeration_ = setup.vertical_exaggeration > 0.0 ? setup.vertical_exaggeration
                                                    : std::max(1.0, 0.25 * 2.0 * half_extent_m_ / z_span);
  const double box_height = z_span * exaggeration_ / half_extent_m_;
  const Vec3 target(0.0, 0.0, 0.35 * box_height);
  const Vec3 direction(std::cos(setup.elevation_rad) * std::cos(setup.azimuth_rad),
                       std::cos(setup.elevation_rad) * std::sin(setup.azimuth_rad), std::sin(setup.elevation_rad));
  eye_ = target + setup.distance * direction;
  forward_ = (target - eye_).normalized();
  right_ = forward_.cross(Vec3::UnitZ()).normalized();
  up_ = right_.cross(forward_);

  // Fit the projected corners of the whole box into the viewport, centred.
  std::array<Vec3, 8> corners;
  for (int k = 0; k < 8; ++k) {
    corners[std::size_t(k)] = Vec3((k & 1) ? bounds.x_max_m : bounds.x_min_m, (k & 2) ? bounds.y_max_m : bounds.y_min_m,
                                   (k & 4) ? z_high_m : z_low_m);
  }
  fit_points(corners, viewport_x, viewport_y, viewport_width, viewport_height);
}

void PerspectiveCamera::fit_points(std::span<const Vec3> world_m, double viewport_x, double viewport_y,
                                   double viewport_width, double viewport_height) noexcept {
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  for (const Vec3& p : world_m) {
    const Vec3 c = camera_space(p);
    if (!(c.z() > 1e-9)) continue;
    const double sx = c.x() / c.z();
    const double sy = -c.y() / c.z();
    min_x = std::min(min_x, sx);
    max_x = std::max(max_x, sx);
    min_y = std::min(min_y, sy);
    max_y = std::max(max_y, sy);
  }
  if (!(max_x >= min_x) || !(max_y >= min_y)) return;
  scale_ = std::min(viewport_width / std::max(max_x - min_x, 1e-12), viewport_height / std::max(max_y - min_y, 1e-12));
  offset_x_ = viewport_x + 0.5 * viewport_width - scale_ * 0.5 * (min_x + max_x);
  offset_y_ = viewport_y + 0.5 * viewport_height - scale_ * 0.5 * (min_y + max_y);
}

Vec3 PerspectiveCamera::to_view_frame(const Vec3& world_m) const noexcept {
  return {(world_m.x() - centre_m_.x()) / half_extent_m_, (world_m.y() - centre_m_.y()) / half_extent_m_,
          (world_m.z() - z_low_m_) * exaggeration_ / half_extent_m_};
}

Vec3 PerspectiveCamera::camera_space(const Vec3& world_m) const noexcept {
  const Vec3 d = to_view_frame(world_m) - eye_;
  return {d.dot(right_), d.dot(up_), d.dot(forward_)};
}

ScreenPoint PerspectiveCamera::project(const Vec3& world_m) const noexcept {
  const Vec3 c = camera_space(world_m);
  const double depth = std::max(c.z(), 1e-9);
  return {offset_x_ + scale_ * c.x() / depth, offset_y_ - scale_ * c.y() / depth, c.z()};
}

}  // namespace uavplan::plot
