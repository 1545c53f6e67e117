#include "uavplan/local/taut_detour.hpp"

#include <utility>

#include "local_replan_support.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/planners/path_relaxation.hpp"

namespace uavplan {

std::vector<Vec3> taut_candidate(const LocalProblem& p, std::span<const Vec3> detour,
                                 std::chrono::steady_clock::time_point deadline) {
  // The planners check each change against the corners at the ends too (the approach into
  // local_start, the departure from local_goal), so the joins are kept, not just the legs.
  const PlanningProblem pb{p.map,        p.vehicle,      p.validator,     p.cost,     p.local_start,
                           p.local_goal, p.max_length_m, p.approach_from, p.depart_to};
  std::vector<Vec3> points(detour.begin(), detour.end());
  PathRelaxationOptions relax;
  relax.deadline = deadline;
  relax.stop = p.stop;
  shortcut_path(pb, points, relax);
  relax_waypoints(pb, points, relax);
  return points;
}

bool adopt_if_certified_and_cheaper(const LocalProblem& p, std::vector<Vec3> candidate, LocalResult& result) {
  if (result.status != LocalStatus::Success || candidate.size() < 2) return false;
  // A path that does not end where the reference is left and rejoined is no detour of it.
  if (candidate.front() != p.local_start || candidate.back() != p.local_goal) return false;
  const CostBreakdown cost = p.cost.evaluate(candidate);
  if (!(cost.total < result.cost.total)) return false;
  // The planners' local checks are not the judge: the joined detour is validated as every
  // detour a replanner returns is (a feasible screen is the full report).
  ValidationReport verdict = local_detail::screen_detour(p, candidate);
  if (!verdict.feasible()) return false;
  result.detour = std::move(candidate);
  result.verdict = std::move(verdict);
  result.cost = cost;
  return true;
}

bool pull_detour_taut(const LocalProblem& p, LocalResult& result, std::chrono::steady_clock::time_point deadline) {
  if (result.status != LocalStatus::Success || result.detour.size() < 3) return false;
  if (p.stop.stop_requested() || std::chrono::steady_clock::now() >= deadline) return false;
  return adopt_if_certified_and_cheaper(p, taut_candidate(p, result.detour, deadline), result);
}

}  // namespace uavplan
