#include "uavplan/planners/planner_support.hpp"

#include <string>

namespace uavplan {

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
