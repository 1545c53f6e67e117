#pragma once
// Small pieces every global planner shares, so their failure reasons and result tails read
// the same.
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/search/best_first_search.hpp"
#include "uavplan/vehicle/point_refusal.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// Checks start and goal with point_ok; on failure sets status StartInfeasible or
/// GoalInfeasible with explain_point_infeasible's words and returns false.
bool check_endpoints(const PlanningProblem& problem, PlanResult& result);

/// Maps the search core's status onto the planner's; Found -> Success.
PlanStatus to_plan_status(SearchStatus status) noexcept;

/// Common tail of every global planner: fills the trajectory, the validator's verdict
/// (against problem.max_range_m) and the cost breakdown from the final waypoints.
void finish_plan_result(const PlanningProblem& problem, std::vector<Vec3> points, PlanResult& result);

}  // namespace uavplan
