#pragma once
#include <span>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan::plot {

/// A point on the image: pixels (y down) and its distance from the camera along the view
/// axis (larger is farther; the painter's algorithm draws far first).
struct ScreenPoint {
  double x = 0.0;
  double y = 0.0;
  double depth = 0.0;
};

/// Where to look from and how to fit the scene; angles in radians.
struct CameraSetup {
  /// Horizontal direction from the scene centre to the camera, from +x counter-clockwise;
  /// the default looks from the south-south-west, like MATLAB's default 3D view.
  double azimuth_rad = -2.05;
  /// Height of the camera above the horizon seen from the scene centre.
  double elevation_rad = 0.66;
  /// Camera distance in units of the scene's horizontal half-extent (smaller = stronger
  /// perspective).
  double distance = 3.2;
  /// Vertical stretch; <= 0 chooses one so the height range is a quarter of the width.
  double vertical_exaggeration = 0.0;
};

/// Perspective projection of a map's box [x, y bounds] x [z_low, z_high] into a viewport
/// rectangle, scaled so the whole box fits. Heights are exaggerated so relief is visible
/// on maps tens of kilometres wide.
class PerspectiveCamera {
 public:
  PerspectiveCamera(const MapBounds& bounds, double z_low_m, double z_high_m, const CameraSetup& setup,
                    double viewport_x, double viewport_y, double viewport_width, double viewport_height);

  ScreenPoint project(const Vec3& world_m) const noexcept;
  /// Re-scales so that these points (what is actually drawn) fill the viewport; the box
  /// fit of the constructor leaves empty corners where the map is low.
  void fit_points(std::span<const Vec3> world_m, double viewport_x, double viewport_y, double viewport_width,
                  double viewport_height) noexcept;
  /// Unit vector of the view direction in the exaggerated frame (for back-face tests).
  const Vec3& forward() const noexcept { return forward_; }
  /// Camera position in the same frame.
  const Vec3& eye() const noexcept { return eye_; }
  /// Position in the exaggerated, normalised frame the camera works in.
  Vec3 to_view_frame(const Vec3& world_m) const noexcept;
  double vertical_exaggeration() const noexcept { return exaggeration_; }

 private:
  Vec3 camera_space(const Vec3& world_m) const noexcept;

  Vec2 centre_m_;
  double half_extent_m_ = 1.0;
  double z_low_m_ = 0.0;
  double exaggeration_ = 1.0;
  Vec3 eye_;
  Vec3 forward_;
  Vec3 right_;
  Vec3 up_;
  double scale_ = 1.0;
  double offset_x_ = 0.0;
  double offset_y_ = 0.0;
};

}  // namespace uavplan::plot
