#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/sim/point_mass.hpp"

namespace uavplan {

struct GuidanceOptions {
  /// Carrot distance along the plan, metres. About the turn radius: shorter oscillates
  /// at the rate limits, longer cuts corners wider.
  double lookahead_m = 250.0;
  /// A waypoint is passed when the vehicle comes this close (3D), metres; it is also
  /// passed when the vehicle crosses the bisector plane there.
  double acceptance_radius_m = 50.0;
  /// Proportional gains from angle error to rate command, 1/s (then clamped to eta, mu).
  double yaw_gain_per_s = 1.0;
  double pitch_gain_per_s = 1.0;
  /// Points of the plan ahead (within the look-ahead) the vertical channel must clear.
  std::size_t vertical_samples = 8;
};

/// Where the vehicle is along a plan: on the segment plan[target-1] -> plan[target] at
/// fraction t (horizontal projection), s_m metres of 3D plan length from plan[0].
struct PlanPosition {
  std::size_t target = 1;
  double t = 0.0;
  double s_m = 0.0;
  Vec3 point = Vec3::Zero();  ///< the projection on the plan
};

/// Waypoint-following guidance: lateral pure pursuit of a carrot one look-ahead along the
/// plan, vertical "clear everything ahead": the flight-path angle is the largest of the
/// angles to plan points within the look-ahead, so the vehicle levels off before a valley
/// ends and climbs before a crest, staying on or above the plan instead of cutting
/// through it. Commands are proportional on the angle errors and clamped by the
/// kinematics. Stateless: the target index lives with the caller (plans get spliced).
class WaypointGuidance {
 public:
  explicit WaypointGuidance(GuidanceOptions options) noexcept : options_(options) {}

  /// Moves target forward past waypoints reached (acceptance radius) or passed (bisector
  /// plane); never past the last waypoint.
  std::size_t advance_target(const Vec3& position, std::span<const Vec3> plan,
                             std::size_t target) const noexcept;
  /// Horizontal projection of the position on the current segment.
  PlanPosition locate(const Vec3& position, std::span<const Vec3> plan,
                      std::size_t target) const noexcept;
  RateCommand command(const VehicleState& state, std::span<const Vec3> plan,
                      std::size_t target) const noexcept;

  const GuidanceOptions& options() const noexcept { return options_; }

 private:
  GuidanceOptions options_;
};

/// Point at 3D arc length distance_m beyond `from` (which lies on segment target-1 ->
/// target), following the polyline; clamps at the last waypoint.
Vec3 point_along_plan(std::span<const Vec3> plan, const PlanPosition& from, double distance_m) noexcept;
/// Cumulative 3D arc length at each waypoint.
std::vector<double> cumulative_length_m(std::span<const Vec3> plan);

}  // namespace uavplan
