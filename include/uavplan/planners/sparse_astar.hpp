#pragma once
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

/// Tuning of the sparse A* search (SPEC §6.1). Lengths in metres. Values left unset are
/// derived from the vehicle at plan time (documented per field); parameters() reports an
/// unset value as 0.
struct SparseAStarOptions {
  /// Headings in the fan around the parent heading, spread evenly over
  /// [-theta_max, +theta_max]. Odd, so that flying straight on is always a child.
  int heading_branches = 7;
  /// Climb angles spread evenly over [-phi_max, +phi_max]. Odd, so level flight is a child.
  int climb_branches = 5;
  /// The fan's widest turn and climb; unset = the vehicle's theta_max and phi_max. Never
  /// wider than those. A turn whose fillet needs more than half a step is refused at every
  /// node (corner_ok's half-leg rule), so a fan wider than that only wastes children: the
  /// retry after an exhausted search narrows it to what fits (see exhausted_retry_*).
  std::optional<double> max_fan_turn_rad;
  std::optional<double> max_fan_climb_rad;
  /// 3D length of every edge; unset = the vehicle's l_min (eq. 3), the paper's choice.
  std::optional<double> step_length_m;
  /// Duplicate-detection cell, horizontal side; unset = the step. Half the step costs
  /// about 3-5x the expansions on the paper scenes for a path within 1% after the
  /// improvement stages (docs/planners.md).
  std::optional<double> cell_xy_m;
  /// Duplicate-detection cell, vertical side; unset = half the step (500 m on the paper
  /// mountain, 50 m in the paper city).
  std::optional<double> cell_z_m;
  /// Heading bins of the duplicate key over 360 deg; unset = one per fan spacing, so
  /// every heading the fan can reach has its own bin.
  std::optional<int> heading_bins;
  /// A node this close to the goal (3D) tries a direct final leg into it; unset =
  /// 1.5 x step, so the last leg is never much longer than the others.
  std::optional<double> goal_radius_m;
  /// Heuristic and range bound from an obstacle-aware cost-to-go (CostToGoGrid: columns
  /// no altitude can fly, under an above-datum ceiling) instead of the straight line alone.
  /// Both stay lower bounds, so the search stays admissible; off gives w1 x distance.
  /// Off by default until the missions and campaigns that depend on today's reference
  /// path are re-run with it (docs/performance.md, "Faster, stronger global search").
  bool obstacle_aware_heuristic = false;
  /// Weighted A*: f = g + heuristic_weight x h. 1 is plain A* (optimal on the lattice);
  /// w > 1 expands far fewer nodes for a path whose J is at most w times the lattice's
  /// optimum (bounded suboptimal), which the continuous post-optimisation of the improved
  /// planner then pulls taut. Must be finite and >= 1.
  double heuristic_weight = 1.0;
  /// When the lattice is exhausted without reaching the goal, search once more with this
  /// many climb branches (odd, in [1, 63]; ignored unless more than climb_branches) before
  /// reporting no path. The fan's climbs at step l_min are coarse (+-259 and +-500 m with
  /// 5 branches on the paper mountain), so a vertical band narrower than that between
  /// the terrain and the ceiling is invisible to it; 13 branches resolve 87 m. Only a
  /// search that would have failed runs twice, so every path found at the first attempt
  /// is unchanged. 0 = no retry.
  int exhausted_retry_climb_branches = 13;
  /// Lazy edge checks: a successor enters the open list with its exact cost but before the
  /// validator's point, segment and corner checks, which run only when the search takes it
  /// off the list (a refused one frees its cell). Most successors are never taken, so
  /// most checks are never made. A refused successor may have pushed a feasible one for the
  /// same cell out before, so the search is no longer optimal on the lattice, and it may
  /// be exhausted where the eager one is not: then the eager search runs (and after it the
  /// finer retry above). Off everywhere: on the paper scenes it was no faster and its paths
  /// were worse (docs/performance.md, "Refined sparse A*").
  bool lazy_edge_checks = false;
  /// Before the lattice, the straight flight start -> goal: when the validator certifies it
  /// and it has no exposure it is optimal (J is the heuristic's lower bound), and it is
  /// returned at once; certified with exposure, it is kept and returned when the lattice
  /// finds nothing cheaper or nothing at all.
  bool try_direct_flight = true;
  /// When the lattice is exhausted (and after the finer-climb retry): search again with
  /// the fan fitted to the step (turns and climb changes whose fillets fit in half a leg,
  /// when the vehicle's limits allow wider ones) and then with twice the heading branches,
  /// and finish the best partial path of any search by a straight leg into the goal, before
  /// no path is reported. Only a search that would have failed runs more, so a path found
  /// at the first attempt is unchanged.
  bool exhausted_refinement = true;
};

/// The paper's baseline global planner (Szczerba et al. 2000): A* over position + heading,
/// children only inside the manoeuvre envelope (a heading fan within +-theta_max and climb
/// angles within +-phi_max at step l_min), pruned at once by the validator's segment check
/// (clearance, no-fly zones, ceiling, map bounds) and by the range bound
/// g_length + (lower bound of the remaining length) > l_max. Edge cost is the cost model's eq. 13 segment cost and
/// the heuristic its admissible lower bound, so the result is optimal on the discretised
/// search graph (up to the duplicate cells). The heuristic is w1 times the larger of the
/// 3D distance and CostToGoGrid's bound. Without problem.approach_from the first heading is free (any heading at
/// take-off); with it the first turn is limited like every other one.
class SparseAStar final : public GlobalPlanner {
 public:
  explicit SparseAStar(SparseAStarOptions options = {});
  ~SparseAStar() override;
  SparseAStar(SparseAStar&&) noexcept;
  SparseAStar& operator=(SparseAStar&&) noexcept;

  std::string_view name() const override { return "sparse-astar"; }
  std::vector<PlannerParameter> parameters() const override;
  /// Throws std::invalid_argument for options that make no sense (even branch counts,
  /// non-positive lengths).
  PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) override;

  const SparseAStarOptions& options() const noexcept { return options_; }

 private:
  struct Workspace;
  SparseAStarOptions options_;
  // The search's node storage and open list, kept between plans so re-planning reuses them.
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace uavplan
