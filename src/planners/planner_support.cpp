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
  const double gap = p.z() - map.obstacle_height_m(p.x(), p.y());
  if (gap < limits.min_clearance_m) {
    return "too close to the terrain: " + metres(gap) + " above the equivalent height, " +
           metres(limits.min_clearance_m) + " clearance needed";
  }
  if (const NoFlyZone* zone = map.no_fly_zone_at(p)) {
    return "inside no-fly zone '" + zone->name + "'";
  }
  const Ceiling& c = limits.ceiling;
  if (c.reference == Ceiling::Reference::AboveDatum) {
    return "above the ceiling: altitude " + metres(p.z()) + ", ceiling " + metres(c.value_m);
  }
  if (c.reference == Ceiling::Reference::AboveGround) {
    return "above the ceiling: " + metres(p.z() - map.ground_height_m(p.x(), p.y())) +
           " above ground, ceiling " + metres(c.value_m) + " above ground";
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

void finish_plan_result(const PlanningProblem& problem, std::vector<Vec3> points,
                        PlanResult& result) {
  result.trajectory = Trajectory{};
  result.trajectory.points = std::move(points);
  result.verdict = problem.validator.validate(result.trajectory.points, problem.max_range_m);
  result.cost = problem.cost.evaluate(result.trajectory.points);
}

}  // namespace uavplan
