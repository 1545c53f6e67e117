#pragma once
#include <cstddef>
#include <cstdint>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

/// Altitude along a piece as a polynomial of the piece parameter u in [0, 1]:
/// z(u) = c0 + c1 u + c2 u^2 (a grade, or a parabolic pitch transition).
struct AltitudeProfile {
  double c0 = 0.0;
  double c1 = 0.0;
  double c2 = 0.0;

  double at(double u) const noexcept { return c0 + u * (c1 + u * c2); }
  /// dz/du.
  double slope(double u) const noexcept { return c1 + 2.0 * c2 * u; }
  /// Smallest and largest z on [u0, u1] (the vertex counts when inside).
  void range(double u0, double u1, double& z_min, double& z_max) const noexcept;
};

/// One piece of a flyable path (SPEC §4.1): in the horizontal plane a straight line or a
/// circular arc, traversed at constant horizontal speed as u goes from 0 to 1, with an
/// altitude profile over u. Lines with linear altitude are legs; arcs are turn fillets;
/// quadratic altitude is a pitch transition. Every check of the validator, the cost and
/// the guidance is made on pieces.
struct PathPiece {
  enum class Shape : std::uint8_t { Line, Arc };

  Shape shape = Shape::Line;
  /// Line: horizontal start and end.
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  /// Arc: centre, radius, start angle and signed sweep (positive = counter-clockwise, a
  /// left turn); position(u) = centre + radius (cos, sin)(start_angle + u sweep).
  Vec2 centre = Vec2::Zero();
  double radius_m = 0.0;
  double start_angle_rad = 0.0;
  double sweep_rad = 0.0;

  AltitudeProfile z;
  /// Horizontal length of the piece, metres.
  double horizontal_length_m = 0.0;
  /// Index of the waypoint leg (p_leg -> p_leg+1) the piece belongs to, for reports.
  std::size_t leg = 0;

  bool is_arc() const noexcept { return shape == Shape::Arc; }
  Vec2 horizontal_at(double u) const noexcept;
  Vec3 at(double u) const noexcept {
    const Vec2 h = horizontal_at(u);
    return {h.x(), h.y(), z.at(u)};
  }
  /// Direction of travel in the horizontal plane, radians from +x towards +y.
  double heading_at(double u) const noexcept;
  /// Signed horizontal curvature, 1/m (positive = turning left); 0 on lines.
  double curvature() const noexcept;
  /// dz / d(horizontal distance) at u; +-infinity for a vertical piece that climbs.
  double grade_at(double u) const noexcept;
  /// Length in 3D (closed form), metres.
  double length_m() const noexcept;
  /// Horizontal bounding box (exact for arcs).
  MapBounds horizontal_bounds() const noexcept;
  /// Arc: the parameter u in (0, 1) at which the arc passes angle `angle_rad`, or -1.
  double arc_parameter(double angle_rad) const noexcept;
  /// A copy restricted to u in [u0, u1], re-parameterised to [0, 1].
  PathPiece sub_piece(double u0, double u1) const noexcept;

  static PathPiece line(const Vec3& a, const Vec3& b, std::size_t leg) noexcept;
};

}  // namespace uavplan
