#pragma once
// The geometric steps of the replanning state machine (docs/simulation.md): check the
// rest of a plan, pick where a detour starts and where it may end, and splice it in.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/map_bounds.hpp"
#include "uavplan/sim/waypoint_guidance.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// Safety of the plan from the vehicle's projection on (point, plan[target], ..., goal).
struct RemainingCheck {
  /// Violations that make the plan unsafe to fly (clearance, no-fly zone, ceiling, out of
  /// bounds); eq. 3, 6 and 7 at the vehicle's own position are not its business.
  std::vector<Violation> safety;
  /// Plan arc length (from plan[0]) of the first and last unsafe sample; nullopt if safe.
  std::optional<double> first_bad_s_m;
  std::optional<double> last_bad_s_m;
  double exposure_m = 0.0;
  bool safe() const noexcept { return safety.empty(); }
};

RemainingCheck check_remaining(const TrajectoryValidator& validator, const CostModel& cost,
                               std::span<const Vec3> plan, const PlanPosition& from);

/// Where a detour starts: on segment plan[segment_end - 1] -> plan[segment_end], equal to
/// plan[segment_end] when at_waypoint.
struct DetourStart {
  std::size_t segment_end = 1;
  Vec3 point = Vec3::Zero();
  bool at_waypoint = false;
  /// The point flown before it (for the join turn); a virtual point on the same line when
  /// the real leg before it is shorter than l_min (short_leg).
  Vec3 approach_from = Vec3::Zero();
  bool short_leg = false;
  double s_m = 0.0;  ///< plan arc length at the point
};

/// The earliest start at least lead_m ahead of the vehicle (or min_lead_m when the unsafe
/// part is closer) whose leg from the previous waypoint keeps l_min; nullopt with a
/// reason when the unsafe part is closer than min_lead_m.
std::optional<DetourStart> choose_detour_start(std::span<const Vec3> plan,
                                               const PlanPosition& vehicle, double lead_m,
                                               double min_lead_m, double min_leg_m,
                                               std::optional<double> first_bad_s_m,
                                               std::string& reason);

/// Candidate local goals: waypoint indices after the start, from the first one past the
/// unsafe part and outside every footprint (grown by margin_m), then farther ones; at
/// most max_count, the goal last.
std::vector<std::size_t> candidate_local_goals(std::span<const Vec3> plan, const DetourStart& start,
                                               std::optional<double> last_bad_s_m,
                                               std::span<const MapBounds> footprints,
                                               double margin_m, std::size_t max_count);

/// plan[0 .. start] + detour (start .. local goal) + plan[goal_index + 1 ..].
std::vector<Vec3> splice_detour(std::span<const Vec3> plan, const DetourStart& start,
                                std::span<const Vec3> detour, std::size_t goal_index);

/// The point flown after plan[goal_index]: the next waypoint, or, at the mission goal, a
/// virtual point l_min past it, level, on the horizontal line of the last leg (so the
/// detour arrives in a direction the old plan allowed), pulled in until the validator
/// accepts it as a point.
Vec3 depart_point(std::span<const Vec3> plan, std::size_t goal_index,
                  const TrajectoryValidator& validator);

}  // namespace uavplan
