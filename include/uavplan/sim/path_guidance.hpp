#pragma once
#include <cstddef>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/sim/point_mass.hpp"

namespace uavplan {

/// Where along a flyable path: piece index and parameter u on it.
struct PathProgress {
  std::size_t piece = 0;
  double u = 0.0;
};

/// The vehicle against the path it follows.
struct TrackError {
  PathProgress at;  ///< the path point closest to the vehicle (horizontally)
  Vec3 point = Vec3::Zero();
  double cross_track_m = 0.0;  ///< horizontal distance, positive when left of the path
  double above_m = 0.0;        ///< vehicle altitude minus the path's there
  bool past_end = false;       ///< the vehicle is beyond the path's last point
};

struct PathGuidanceOptions {
  /// The heading aims back at the path so that a cross-track error would close over this
  /// horizontal distance, metres (a few steps of flight).
  double cross_track_length_m = 120.0;
  /// The same for an altitude error.
  double altitude_length_m = 120.0;
  /// Pieces looked at past the current one when the vehicle moves on.
  std::size_t look_ahead_pieces = 8;
};

/// Follows a flyable path (SPEC §4.1: the simulator flies the certified arcs, not the
/// polyline). Each step the guidance asks for the heading and flight-path angle that the
/// path has one step of flight ahead (feed-forward: on an arc that is exactly the arc's
/// turn rate), corrected towards the path by the cross-track and altitude errors, and
/// turns that into rate commands for the step. The certified radii use only a fraction of
/// the rate limits (VehicleLimits::planning_rate_fraction), so the correction has room
/// even in a turn. Stateless: the progress lives with the caller.
class PathGuidance {
 public:
  PathGuidance(PathGuidanceOptions options, double time_step_s) noexcept : options_(options), dt_(time_step_s) {}

  /// The closest point, searching forward from `hint` (monotone progress).
  TrackError locate(const FlyablePath& path, const Vec3& position, PathProgress hint) const noexcept;
  RateCommand command(const VehicleState& state, double speed_mps, const FlyablePath& path,
                      const TrackError& where) const noexcept;

  const PathGuidanceOptions& options() const noexcept { return options_; }

 private:
  PathGuidanceOptions options_;
  double dt_;
};

/// Progress horizontal_m metres of horizontal distance beyond `from` (clamped at the end).
PathProgress advance_along(const FlyablePath& path, PathProgress from, double horizontal_m) noexcept;
/// Flight-path angle of a piece at u, radians (positive up).
double flight_path_angle_rad(const PathPiece& piece, double u) noexcept;

}  // namespace uavplan
