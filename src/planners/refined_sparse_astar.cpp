#include "uavplan/planners/refined_sparse_astar.hpp"

#include <utility>

namespace uavplan {

ImprovedSparseAStarOptions refined_sparse_astar_options() {
  ImprovedSparseAStarOptions o;
  o.search.obstacle_aware_heuristic = true;
  // Chosen over 1.0 and 1.2, and 5, 9 and 13 climb branches, on the pairs of
  // docs/performance.md: 1.0 triples the mountain's time for no better median, 1.2 and 13 branches
  // let some city pairs end over 1.02 x OMPL's J, 5 branches miss the mountain's passes.
  o.search.heuristic_weight = 1.1;
  o.search.climb_branches = 9;
  o.shortcut = true;
  o.relax_waypoints = true;
  // The middle of the factors 1.06-1.3 that bring mountain pair 72 of the random pairs from
  // 2.5 % over OMPL's best to 0.2 % (docs/performance.md, "The range-limited pair"); 1.05
  // does not, since the loosened search is as uneven in l_max as the first.
  o.loose_range_factor = 1.1;
  return o;
}

RefinedSparseAStar::RefinedSparseAStar() : planner_(refined_sparse_astar_options()) {}
RefinedSparseAStar::RefinedSparseAStar(ImprovedSparseAStarOptions options) : planner_(std::move(options)) {}

}  // namespace uavplan
