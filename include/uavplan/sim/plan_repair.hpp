#pragma once
// The geometric steps of the replanning state machine (docs/simulation.md): check the
// rest of a plan, pick where a detour starts and where it may end, and splice it in.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// Where a point is along a waypoint polyline: on the leg plan[target-1] -> plan[target]
/// at fraction t (horizontal projection), s_m metres of 3D polyline length from plan[0].
struct PlanPosition {
  std::size_t target = 1;
  double t = 0.0;
  double s_m = 0.0;
  Vec3 point = Vec3::Zero();  ///< the projection on the polyline
};

/// Cumulative 3D polyline length at each waypoint.
std::vector<double> cumulative_length_m(std::span<const Vec3> plan);
/// The projection of p on leg `leg` (plan[leg] -> plan[leg + 1]).
PlanPosition locate_on_leg(std::span<const Vec3> plan, const Vec3& p, std::size_t leg);
/// Point at 3D polyline length distance_m beyond `from`, clamped at the last waypoint.
Vec3 point_along_plan(std::span<const Vec3> plan, const PlanPosition& from, double distance_m) noexcept;

/// Safety of a plan's flyable path from 3D path length from_m on.
struct RemainingCheck {
  /// Violations that make the plan unsafe to fly (clearance, lateral clearance, no-fly
  /// zone, ceiling, out of bounds).
  std::vector<Violation> safety;
  /// Polyline length (from plan[0], as PlanPosition::s_m) of the first and last unsafe
  /// point, to a metre; nullopt if safe.
  std::optional<double> first_bad_s_m;
  std::optional<double> last_bad_s_m;
  double exposure_m = 0.0;
  bool safe() const noexcept { return safety.empty(); }
};

RemainingCheck check_remaining(const TrajectoryValidator& validator, const CostModel& cost, const FlyablePath& path,
                               double from_m);

/// Where a detour starts: on segment plan[segment_end - 1] -> plan[segment_end], equal to
/// plan[segment_end] when at_waypoint.
struct DetourStart {
  std::size_t segment_end = 1;
  Vec3 point = Vec3::Zero();
  bool at_waypoint = false;
  /// The point flown before it (for the join turn); when the real leg before it is shorter
  /// than l_min (short_leg), where the straight left before the start begins (the
  /// vehicle, or the waypoint the start lies past): the detour's first fillet must fit it.
  Vec3 approach_from = Vec3::Zero();
  bool short_leg = false;
  double s_m = 0.0;  ///< plan arc length at the point
};

/// The earliest start at least lead_m ahead of the vehicle (or min_lead_m when the unsafe
/// part is closer) whose leg from the previous waypoint keeps l_min; nullopt with a
/// reason when the unsafe part is closer than min_lead_m.
std::optional<DetourStart> choose_detour_start(std::span<const Vec3> plan, const PlanPosition& vehicle, double lead_m,
                                               double min_lead_m, double min_leg_m, std::optional<double> first_bad_s_m,
                                               std::string& reason);

/// Candidate local goals: waypoint indices after the start, from the first one past the
/// unsafe part and outside every footprint (grown by margin_m), then farther ones; at
/// most max_count, the goal last.
std::vector<std::size_t> candidate_local_goals(std::span<const Vec3> plan, const DetourStart& start,
                                               std::optional<double> last_bad_s_m,
                                               std::span<const MapBounds> footprints, double margin_m,
                                               std::size_t max_count);

/// plan[0 .. start] + detour (start .. local goal) + plan[goal_index + 1 ..].
std::vector<Vec3> splice_detour(std::span<const Vec3> plan, const DetourStart& start, std::span<const Vec3> detour,
                                std::size_t goal_index);

/// The point flown after plan[goal_index]: the next waypoint, or, at the mission goal, a
/// virtual point l_min past it, level, on the horizontal line of the last leg (so the
/// detour arrives in a direction the old plan allowed), pulled in until the validator
/// accepts it as a point.
Vec3 depart_point(std::span<const Vec3> plan, std::size_t goal_index, const TrajectoryValidator& validator);

}  // namespace uavplan
