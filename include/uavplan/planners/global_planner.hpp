#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "uavplan/core/stop_token.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

/// One planning query. The map, validator and cost are borrowed, never copied; the
/// facade (uavplan::Mission::problem) makes one from a scenario.
struct PlanningProblem {
  /// The join points are whatever std::optional<Vec3> takes (a point, an optional,
  /// std::nullopt), forwarded so that each member is built from it directly: copying an
  /// empty optional<Vec3> trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.
  template <class Approach = const std::nullopt_t&, class Depart = const std::nullopt_t&>
  PlanningProblem(const MapQuery& map_, const VehicleLimits& vehicle_, const TrajectoryValidator& validator_,
                  const CostModel& cost_, const Vec3& start_, const Vec3& goal_, double max_range_m_,
                  Approach&& approach_from_ = std::nullopt, Depart&& depart_to_ = std::nullopt)
      : map(map_),
        vehicle(vehicle_),
        validator(validator_),
        cost(cost_),
        start(start_),
        goal(goal_),
        max_range_m(max_range_m_),
        approach_from(std::forward<Approach>(approach_from_)),
        depart_to(std::forward<Depart>(depart_to_)) {}

  const MapQuery& map;
  const VehicleLimits& vehicle;
  const TrajectoryValidator& validator;
  const CostModel& cost;
  Vec3 start;
  Vec3 goal;
  /// l_max for this query (eq. 4), metres.
  double max_range_m;
  /// The waypoint flown before start, if any: the first turn at start is then limited too
  /// (local replanning joins an existing path).
  std::optional<Vec3> approach_from;
  /// The waypoint flown after goal, if any: the turn at goal is then limited too.
  std::optional<Vec3> depart_to;
};

/// Budgets every planner honours.
struct PlannerOptions {
  double time_budget_s = 30.0;
  std::size_t node_budget = 20'000'000;
  /// A stop request ends the search as the time budget would (status TimeBudget, a reason
  /// that says it was stopped).
  StopToken stop{};
  /// The sparse planners' last resorts before no path (another planner's search, then the
  /// finest lattice: docs/planners.md, "No path only when the lattices have run out"). In
  /// flight the replanners switch them off: there a decision's time counts, the hold exits
  /// run a finer planner and grid A* of their own, and no path is answered by a safe hold.
  bool last_resorts = true;
};

enum class PlanStatus {
  Success,          ///< a trajectory was found (see the verdict for feasibility)
  StartInfeasible,  ///< the start breaks a constraint (terrain, no-fly zone, bounds ...)
  GoalInfeasible,
  NoPath,  ///< the search space is exhausted: unreachable within the limits
  NodeBudget,
  TimeBudget,
};
std::string_view to_string(PlanStatus status) noexcept;

struct PlanStats {
  double wall_time_s = 0.0;
  std::size_t nodes_expanded = 0;
  std::size_t nodes_generated = 0;
  /// Successors a lazy search queued and then refused when it took them (0 otherwise).
  std::size_t nodes_refused = 0;
  /// Successors the sparse searches dropped because their length, plus a lower bound on
  /// the rest, passed the range (0 for the other planners): where the range bound the
  /// search, its answer need not be the cheapest route that fits (ImprovedSparseAStarOptions::
  /// loose_range_factor).
  std::size_t nodes_range_pruned = 0;
  std::size_t open_peak = 0;
};

/// What a planner returns. The verdict is always the validator's, never the planner's
/// own opinion; an infeasible path is returned with its violations, not hidden.
struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::string reason;
  /// The waypoints.
  Trajectory trajectory;
  /// What is flown along them (legs, fillets, pitch transitions): what the verdict and
  /// the cost are about.
  FlyablePath path;
  ValidationReport verdict;
  CostBreakdown cost;
  PlanStats stats;

  bool found() const noexcept { return status == PlanStatus::Success; }
  bool feasible() const noexcept { return found() && verdict.feasible(); }
};

/// A tunable parameter as a planner declares it (name, value), so tools and benchmarks
/// can record and sweep parameters without knowing the planner.
using PlannerParameter = std::pair<std::string, double>;

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  virtual std::string_view name() const = 0;
  virtual std::vector<PlannerParameter> parameters() const = 0;
  virtual PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) = 0;
};

}  // namespace uavplan
