#pragma once
// A loiter circle: private to src/sim (the hold of the contingency, the circle an escape
// manoeuvre ends on).
#include <array>
#include <cmath>
#include <numbers>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/path_piece.hpp"

namespace uavplan::sim_detail {

/// A level loiter circle entered tangentially at `entry` with heading `heading`.
struct HoldPattern {
  Vec2 centre = Vec2::Zero();
  double radius_m = 0.0;
  double altitude_m = 0.0;
  bool left = true;
  double entry_angle_rad = 0.0;

  /// The circle as two half arcs, starting at the entry point.
  std::array<PathPiece, 2> pieces(std::size_t leg) const {
    std::array<PathPiece, 2> out;
    for (int k = 0; k < 2; ++k) {
      PathPiece& p = out[k];
      p.shape = PathPiece::Shape::Arc;
      p.centre = centre;
      p.radius_m = radius_m;
      p.sweep_rad = (left ? 1.0 : -1.0) * std::numbers::pi;
      p.start_angle_rad = entry_angle_rad + k * p.sweep_rad;
      p.z = {altitude_m, 0.0, 0.0};
      p.horizontal_length_m = radius_m * std::numbers::pi;
      p.leg = leg;
    }
    return out;
  }
  static HoldPattern at(const Vec3& entry, double heading, double radius, bool left) {
    HoldPattern h;
    h.radius_m = radius;
    h.altitude_m = entry.z();
    h.left = left;
    const Vec2 normal(-std::sin(heading), std::cos(heading));
    h.centre = horizontal(entry) + (left ? 1.0 : -1.0) * radius * normal;
    const Vec2 r = horizontal(entry) - h.centre;
    h.entry_angle_rad = std::atan2(r.y(), r.x());
    return h;
  }
};

}  // namespace uavplan::sim_detail
