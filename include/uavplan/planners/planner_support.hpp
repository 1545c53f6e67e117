#pragma once
// Small pieces every global planner shares, so their failure reasons and result tails read
// the same.
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/search/best_first_search.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {

/// Why a point cannot be a start or goal, in words ("12.0 m above the equivalent height,
/// 40.0 m clearance needed", "inside no-fly zone 'tower'", ...); empty when
/// validator.point_ok(p) holds. It only explains: the decision is point_ok's.
std::string explain_point_infeasible(const TrajectoryValidator& validator, const Vec3& p);

/// Checks start and goal with point_ok; on failure sets status StartInfeasible or
/// GoalInfeasible with the explanation and returns false.
bool check_endpoints(const PlanningProblem& problem, PlanResult& result);

/// Maps the search core's status onto the planner's; Found -> Success.
PlanStatus to_plan_status(SearchStatus status) noexcept;

/// Common tail of every global planner: fills the trajectory, the validator's verdict
/// (against problem.max_range_m) and the cost breakdown from the final waypoints.
void finish_plan_result(const PlanningProblem& problem, std::vector<Vec3> points, PlanResult& result);

}  // namespace uavplan
