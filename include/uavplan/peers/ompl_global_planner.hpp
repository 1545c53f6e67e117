#pragma once
// OMPL's sampling-based planners as one more GlobalPlanner (optional build,
// UAVPLAN_WITH_PEERS). No OMPL header is exposed: the adapter is compiled in uavplan_peers.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

enum class OmplPlannerKind {
  RrtStar,          ///< ompl::geometric::RRTstar
  InformedRrtStar,  ///< ompl::geometric::InformedRRTstar
  BitStar,          ///< ompl::geometric::BITstar
  RrtConnect,       ///< ompl::geometric::RRTConnect: not optimising, first solution only
};

/// "ompl-rrtstar", "ompl-informed-rrtstar", "ompl-bitstar", "ompl-rrtconnect".
std::string_view to_string(OmplPlannerKind kind) noexcept;

struct OmplPlannerOptions {
  OmplPlannerKind kind = OmplPlannerKind::RrtStar;
  /// Largest tree edge of the RRT family, metres; 0 = OMPL's own default (a fifth of the
  /// state space's longest extent).
  double range_m = 0.0;
  /// Altitude band above the highest clearance floor when the vehicle has no ceiling.
  double headroom_m = 500.0;
};

/// One solution the planner reported while it ran: when (seconds from the start of the
/// solve, set-up excluded) and its waypoints. OMPL's own cost of it is J of the straight
/// polyline; the verdict and J of what is flown come from judging the points.
struct OmplSolution {
  double time_s = 0.0;
  double ompl_cost = 0.0;
  std::vector<Vec3> points;
};

/// An OMPL planner on the project's problem:
///
/// - state space R^3, x and y bounded by the map, z by the altitude band: from the lowest
///   altitude any point of the map allows (clearance floor + required clearance, on the
///   map's grid) to the ceiling (above datum: its value less the band allowance; above
///   ground: the highest ground + ceiling; none: the highest floor + headroom_m);
/// - StateValidityChecker = TrajectoryValidator::point_ok (bounds, clearance from the
///   configuration-space floor, no-fly zones, ceiling);
/// - MotionValidator = TrajectoryValidator::segment_ok (bounds, vertical and lateral
///   clearance exact along the leg, no-fly zones, ceiling) and climb_ok (eq. 7, a
///   property of the straight leg). The turn limit (eq. 6), l_min (eq. 3), the fillets and
///   pitch transitions of SPEC §4.1 and the range (eq. 4) are properties of the whole path,
///   which OMPL cannot express: the verdict of the full validator on the result shows them;
/// - OptimizationObjective = J: motion cost CostModel::segment_cost (w1 length +
///   w2 exposure of the straight motion), state cost 0, motion-cost and cost-to-go
///   heuristics CostModel::lower_bound = w1 x distance (admissible);
/// - goal: the goal state itself.
///
/// plan() runs the planner for options.time_budget_s (RRTConnect stops at its first
/// solution) and returns the best path with the validator's verdict like every planner;
/// history() keeps every improvement of that run. OMPL's random numbers come from its
/// process-wide seed (ompl::RNG::setSeed, set_ompl_seed below). OMPL's console messages
/// are reduced to errors.
class OmplGlobalPlanner final : public GlobalPlanner {
 public:
  explicit OmplGlobalPlanner(OmplPlannerOptions options = {});
  ~OmplGlobalPlanner() override;

  std::string_view name() const override { return to_string(options_.kind); }
  std::vector<PlannerParameter> parameters() const override;
  PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) override;

  /// The solutions of the last plan(), in order (each better than the one before).
  const std::vector<OmplSolution>& history() const noexcept { return history_; }

 private:
  OmplPlannerOptions options_;
  std::vector<OmplSolution> history_;
};

/// The peers' counterpart of make_global_planner (the core factory cannot know them): an
/// OmplGlobalPlanner by its name (to_string of a kind), default options. Throws InputError
/// naming the valid names otherwise.
std::unique_ptr<GlobalPlanner> make_ompl_planner(std::string_view name);
/// Every name make_ompl_planner accepts, in a stable order.
std::vector<std::string> ompl_planner_names();

/// Seeds OMPL's process-wide random number generator. OMPL accepts this only before its
/// first random number generator exists, so call it first; calls after the first are
/// ignored.
void set_ompl_seed(std::uint32_t seed);

/// The planner's verdict and J of given waypoints, as every GlobalPlanner reports them
/// (validate() against problem.max_range_m, CostModel::evaluate of the flyable path).
PlanResult judge_waypoints(const PlanningProblem& problem, std::vector<Vec3> points);

}  // namespace uavplan
