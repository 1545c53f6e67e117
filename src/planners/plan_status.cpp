#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

std::string_view to_string(PlanStatus status) noexcept {
  switch (status) {
    case PlanStatus::Success: return "success";
    case PlanStatus::StartInfeasible: return "start_infeasible";
    case PlanStatus::GoalInfeasible: return "goal_infeasible";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::NodeBudget: return "node_budget_exhausted";
    case PlanStatus::TimeBudget: return "time_budget_exhausted";
  }
  return "unknown";
}

}  // namespace uavplan
