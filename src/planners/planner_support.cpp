#include "uavplan/planners/planner_support.hpp"

#include <cstdio>
#include <string>

#include "uavplan/map/no_fly_zone.hpp"

namespace uavplan {

namespace {

std::string metres(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f m", v);
  return buf;
}

}  // namespace

std::string explain_point_infeasible(const TrajectoryValidator& validator, const Vec3& p) {
  if (validator.point_ok(p)) return {};
  if (!p.allFinite()) return "a coordinate is not finite";
  const MapQuery& map = validator.map();
  const VehicleLimits& limits = validator.limits();
  if (!map.bounds().contains(p.x(), p.y())) return "outside the map bounds";
  if (!validator.flyable_bounds().contains(p.x(), p.y())) {
    return "within " + metres(validator.band_allowance_m()) +
           " of the map's edge (a plan keeps the tracking tolerance from it)";
  }
  const double need = validator.required_clearance_m();
  const double gap = p.z() - map.obstacle_height_m(p.x(), p.y());
  if (gap < need) {
    return "too close to the terrain: " + metres(gap) + " above the equivalent height, " + metres(need) +
           " clearance needed";
  }
  if (const NoFlyZone* zone = map.no_fly_zone_at(p, validator.band_allowance_m())) {
    return (zone->contains(p) ? "inside no-fly zone '" : "within the lateral margin of no-fly zone '") + zone->name +
           "'";
  }
  if (p.z() - map.clearance_floor_m(p.x(), p.y()) < need) {
    return "an obstacle is within the lateral margin of " + metres(map.lateral_margin_m());
  }
  const Ceiling& c = limits.ceiling;
  const double allowance = validator.band_allowance_m();
  // Only a point that is above it is said to be above the ceiling: any other refusal the
  // checks above do not name is reported as such, not as the ceiling.
  if (c.reference == Ceiling::Reference::AboveDatum && p.z() > c.value_m - allowance) {
    return "above the ceiling: altitude " + metres(p.z()) + ", ceiling " + metres(c.value_m - allowance) +
           " after the tracking tolerance";
  }
  // Measured, as the validator does, from the low ground: at or below the real ground.
  const double above_ground = p.z() - map.low_ground_height_m(p.x(), p.y());
  if (c.reference == Ceiling::Reference::AboveGround && above_ground > c.value_m - allowance) {
    return "above the ceiling: " + metres(above_ground) + " above the low ground, ceiling " +
           metres(c.value_m - allowance) + " above ground after the tracking tolerance";
  }
  return "rejected by the validator";
}

bool check_endpoints(const PlanningProblem& problem, PlanResult& result) {
  if (std::string why = explain_point_infeasible(problem.validator, problem.start); !why.empty()) {
    result.status = PlanStatus::StartInfeasible;
    result.reason = "start is infeasible: " + why;
    return false;
  }
  if (std::string why = explain_point_infeasible(problem.validator, problem.goal); !why.empty()) {
    result.status = PlanStatus::GoalInfeasible;
    result.reason = "goal is infeasible: " + why;
    return false;
  }
  return true;
}

PlanStatus to_plan_status(SearchStatus status) noexcept {
  switch (status) {
    case SearchStatus::Found: return PlanStatus::Success;
    case SearchStatus::Exhausted: return PlanStatus::NoPath;
    case SearchStatus::NodeBudget: return PlanStatus::NodeBudget;
    case SearchStatus::TimeBudget: return PlanStatus::TimeBudget;
  }
  return PlanStatus::NoPath;
}

void finish_plan_result(const PlanningProblem& problem, std::vector<Vec3> points, PlanResult& result) {
  result.trajectory = Trajectory{};
  result.trajectory.points = std::move(points);
  result.path = problem.validator.path_of(result.trajectory.points);
  result.verdict = problem.validator.validate(result.path, problem.max_range_m);
  result.cost = problem.cost.evaluate(result.path);
}

}  // namespace uavplan
