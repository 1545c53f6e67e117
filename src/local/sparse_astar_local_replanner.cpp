#include "uavplan/local/sparse_astar_local_replanner.hpp"

#include <chrono>

#include "local_replan_support.hpp"
#include "uavplan/core/deadline.hpp"

namespace uavplan {

namespace {

/// Sparse A* ends with one direct leg into the goal that may be shorter than l_min (the
/// last leg of a whole mission is exempt, eq. 3), but here the reference goes on past
/// local_goal, so it is not. Dropping the waypoint before the goal while that makes the
/// verdict better gives the baseline a fair chance; the validator still decides.
void repair_short_goal_leg(const LocalProblem& problem, LocalResult& result) {
  const double lmin = problem.validator.limits().min_leg_length_m;
  while (!result.verdict.feasible() && result.detour.size() > 2) {
    const std::size_t n = result.detour.size();
    if ((result.detour[n - 1] - result.detour[n - 2]).norm() >= lmin) return;
    std::vector<Vec3> shorter = result.detour;
    shorter.erase(shorter.end() - 2);
    ValidationReport verdict = local_detail::judge_detour(problem, shorter);
    if (verdict.violations.size() >= result.verdict.violations.size()) return;
    result.detour = std::move(shorter);
    result.verdict = std::move(verdict);
  }
}

}  // namespace

SparseAStarLocalReplanner::SparseAStarLocalReplanner(SparseAStarLocalReplannerOptions options)
    : options_(options), planner_(options.search) {}

LocalResult SparseAStarLocalReplanner::replan(const LocalProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  LocalResult result;
  auto finish = [&] {
    // No detour still gets the validator's verdict (too few points), never an empty
    // report that would read as feasible.
    if (result.detour.empty()) result.verdict = problem.validator.validate(std::span<const Vec3>{}, std::nullopt);
    result.wall_time_s = seconds_since(t0);
    return result;
  };
  if (auto why = local_detail::invalid_problem_reason(problem)) {
    result.status = LocalStatus::InvalidProblem;
    result.reason = *why;
    return finish();
  }
  const PlanningProblem query{problem.map,          problem.vehicle,       problem.validator,
                              problem.cost,         problem.local_start,   problem.local_goal,
                              problem.max_length_m, problem.approach_from, problem.depart_to};
  PlannerOptions budget;
  budget.time_budget_s = problem.time_budget_s;
  budget.stop = problem.stop;
  budget.node_budget = options_.node_budget;
  budget.last_resorts = false;  // a replan in flight: PlannerOptions::last_resorts
  PlanResult plan = planner_.plan(query, budget);
  result.iterations = plan.stats.nodes_expanded;
  result.evaluations = plan.stats.nodes_generated;
  result.stop_reason = std::string(to_string(plan.status));
  if (!plan.found()) {
    const bool budget_hit = plan.status == PlanStatus::TimeBudget || plan.status == PlanStatus::NodeBudget;
    result.status = budget_hit ? LocalStatus::Budget : LocalStatus::Infeasible;
    result.reason = "sparse A* found no detour (" + result.stop_reason + "): " + plan.reason;
    return finish();
  }
  result.detour = std::move(plan.trajectory.points);
  result.verdict = local_detail::judge_detour(problem, result.detour);
  repair_short_goal_leg(problem, result);
  result.cost = problem.cost.evaluate(result.detour);
  if (result.verdict.feasible()) {
    result.status = LocalStatus::Success;
    result.reason = "feasible detour";
  } else {
    result.status = LocalStatus::Infeasible;
    result.reason = "sparse A* detour rejected by the validator: " +
                    local_detail::describe_violations(problem, result.verdict, result.detour.size());
  }
  return finish();
}

}  // namespace uavplan
