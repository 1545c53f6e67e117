#include "uavplan/sim/path_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uavplan {

namespace {

/// Unclamped parameter of the horizontal projection of p on a piece (< 0 before it,
/// > 1 past it).
double projection_parameter(const PathPiece& piece, const Vec2& p) noexcept {
  if (!piece.is_arc()) {
    const Vec2 d = piece.to - piece.from;
    const double len2 = d.squaredNorm();
    return len2 > 1e-18 ? d.dot(p - piece.from) / len2 : 1.0;
  }
  const Vec2 r = p - piece.centre;
  if (r.squaredNorm() < 1e-18 || std::abs(piece.sweep_rad) < 1e-15) return 0.5;
  const double mid = piece.start_angle_rad + 0.5 * piece.sweep_rad;
  const double rel = wrap_angle_rad(std::atan2(r.y(), r.x()) - mid);
  return 0.5 + rel / piece.sweep_rad;
}

}  // namespace

double flight_path_angle_rad(const PathPiece& piece, double u) noexcept { return std::atan(piece.grade_at(u)); }

PathProgress advance_along(const FlyablePath& path, PathProgress from, double horizontal_m) noexcept {
  PathProgress at = from;
  double left = horizontal_m;
  while (at.piece < path.pieces.size()) {
    const double len = path.pieces[at.piece].horizontal_length_m;
    const double rest = (1.0 - at.u) * len;
    if (left <= rest && len > 0.0) {
      at.u += left / len;
      return at;
    }
    left -= rest;
    if (at.piece + 1 == path.pieces.size()) {
      at.u = 1.0;
      return at;
    }
    ++at.piece;
    at.u = 0.0;
  }
  return at;
}

TrackError PathGuidance::locate(const FlyablePath& path, const Vec3& position, PathProgress hint) const noexcept {
  TrackError e;
  if (path.pieces.empty()) return e;
  const Vec2 p = horizontal(position);
  std::size_t k = std::min(hint.piece, path.pieces.size() - 1);
  const std::size_t last = std::min(path.pieces.size() - 1, k + options_.look_ahead_pieces);
  double u = projection_parameter(path.pieces[k], p);
  // Move on while the vehicle is past the end of the current piece.
  while (u > 1.0 && k < last) {
    ++k;
    u = projection_parameter(path.pieces[k], p);
  }
  e.past_end = k + 1 == path.pieces.size() && u > 1.0;
  e.at = {k, std::clamp(u, k == hint.piece ? std::min(hint.u, 1.0) : 0.0, 1.0)};
  const PathPiece& piece = path.pieces[e.at.piece];
  e.point = piece.at(e.at.u);
  const double heading = piece.heading_at(e.at.u);
  const Vec2 left(-std::sin(heading), std::cos(heading));
  e.cross_track_m = left.dot(p - horizontal(e.point));
  e.above_m = position.z() - e.point.z();
  return e;
}

RateCommand PathGuidance::command(const VehicleState& state, double speed_mps, const FlyablePath& path,
                                  const TrackError& where) const noexcept {
  RateCommand cmd;
  if (path.pieces.empty() || !(dt_ > 0.0)) return cmd;
  // Where the path is one step of flight ahead: its heading and flight-path angle there
  // are what the vehicle should have at the end of this step.
  const double step_h = speed_mps * std::cos(state.pitch_rad) * dt_;
  const PathProgress ahead = advance_along(path, where.at, step_h);
  const PathPiece& piece = path.pieces[ahead.piece];
  const double heading = piece.heading_at(ahead.u) - std::atan(where.cross_track_m / options_.cross_track_length_m);
  const double pitch = flight_path_angle_rad(piece, ahead.u) - std::atan(where.above_m / options_.altitude_length_m);
  cmd.yaw_rate_radps = wrap_angle_rad(heading - state.yaw_rad) / dt_;
  cmd.pitch_rate_radps = (pitch - state.pitch_rad) / dt_;
  return cmd;
}

}  // namespace uavplan
