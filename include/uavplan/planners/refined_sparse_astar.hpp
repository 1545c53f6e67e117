#pragma once
// Our strongest global planner: the improved sparse A* with every stage beyond the paper
// switched on and the lattice tuned by measurement on 100 random start/goal pairs per
// paper scene against OMPL (docs/performance.md, "Refined sparse A*").
#include "uavplan/planners/improved_sparse_astar.hpp"

namespace uavplan {

/// The refined configuration of ImprovedSparseAStarOptions:
/// - the obstacle-aware cost-to-go heuristic (admissible; CostToGoGrid);
/// - weighted A* with heuristic_weight 1.1: a search path within 10 % of the lattice's
///   optimum for a fraction of the expansions, pulled taut afterwards;
/// - 9 climb branches (vertical steps of about 130 m at l_min = 1 km instead of 259 m), so
///   that narrow vertical bands between terrain and ceiling are on the lattice;
/// - shortcutting and waypoint relaxation (path_relaxation.hpp) before stage (c);
/// - loose_range_factor 1.1: a second plan at 1.1 x l_max where a search of the first
///   dropped a child by the range, kept when certified against the true l_max and cheaper.
ImprovedSparseAStarOptions refined_sparse_astar_options();

/// ImprovedSparseAStar with refined_sparse_astar_options(), under its own name so that
/// reports say which configuration planned. It is not the paper's planner: the paper's is
/// "improved-sparse-astar", which stays the default reference planner.
class RefinedSparseAStar final : public GlobalPlanner {
 public:
  RefinedSparseAStar();
  /// The refined planner with options changed from refined_sparse_astar_options().
  explicit RefinedSparseAStar(ImprovedSparseAStarOptions options);

  std::string_view name() const override { return "refined-sparse-astar"; }
  std::vector<PlannerParameter> parameters() const override { return planner_.parameters(); }
  PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) override {
    return planner_.plan(problem, options);
  }

 private:
  ImprovedSparseAStar planner_;
};

}  // namespace uavplan
