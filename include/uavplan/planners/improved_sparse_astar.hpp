#pragma once
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "uavplan/planners/global_planner.hpp"
#include "uavplan/planners/path_relaxation.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace uavplan {

/// The three post-processing stages of the improved sparse A* (SPEC §6.2); each can be
/// switched off for ablation.
struct ImprovedSparseAStarOptions {
  SparseAStarOptions search;

  /// (a) Keep only feature points: where eq. 15's discrete second difference of x, y
  /// (or of z: a climb that starts or ends) reaches feature_tolerance_m.
  bool extract_feature_points = true;
  /// Eq. 15's threshold. The paper's 10e-5 is in km-sized map units; in metres a
  /// centimetre separates rounding noise on a straight run from a real bend.
  double feature_tolerance_m = 0.01;

  /// (b) Drop a point when the direct leg between its neighbours keeps every constraint
  /// and lowers J; repeated until nothing can be dropped.
  bool reject_redundant_points = true;

  /// (b+) Continuous post-optimisation between (b) and (c), beyond the paper: shortcuts
  /// over several points and waypoint relaxation (path_relaxation.hpp), so that the path
  /// is not tied to the fan's headings and step. Both keep every constraint they touch
  /// and lower J; the result is adopted only when the validator finds no more violations
  /// and the flyable path's J is lower. Off by default for the same reason as
  /// SparseAStarOptions::obstacle_aware_heuristic: it changes the reference path.
  bool shortcut = false;
  bool relax_waypoints = false;
  PathRelaxationOptions relaxation;

  /// (c) Secondary optimisation: merge legs shorter than l_min where that stays feasible,
  /// and subdivide legs longer than 2 l_min into pieces of at least l_min whose inner
  /// points are moved towards terrain_clearance_m above the equivalent height (terrain
  /// following), within the climb limit and the clearance check.
  bool secondary_optimisation = true;
  bool follow_terrain = true;
  double terrain_clearance_m = 100.0;
  /// A subdivided leg keeps its terrain-following heights only when they raise the leg's
  /// J by at most this fraction; otherwise it stays on the chord. J has no altitude term,
  /// so following the ground is never free; this keeps it from undoing stage (b)'s gain.
  double terrain_follow_max_cost_increase = 0.002;

  /// A second plan when the range bound the first: when a search of the first plan dropped
  /// a child by the range (PlanStats::nodes_range_pruned > 0), the lattice is searched
  /// again with loose_range_factor x l_max and improved like the first, and its path is
  /// kept only when, after the shortcut and relaxation, the validator certifies it against
  /// the true l_max and its J is lower. The search prunes by the lattice path's length and
  /// keeps one label per cell whatever its length, so a route whose lattice version does
  /// not fit the range dies even when its relaxed version fits with room to spare
  /// (docs/performance.md, "The range-limited pair"). It runs on what is left of the
  /// budget and stops with the stop token; a plan whose searches never met the range is
  /// unchanged. 1 (or 0) = off, the default here; the refined planner's is measured.
  double loose_range_factor = 1.0;
};

/// Sparse A* followed by feature-point extraction, redundant-point rejection, shortcutting
/// and waypoint relaxation, and the secondary optimisation. Every stage keeps every constraint of SPEC §4 (checked with
/// the validator's own predicates); the result goes through the validator like any other.
class ImprovedSparseAStar final : public GlobalPlanner {
 public:
  explicit ImprovedSparseAStar(ImprovedSparseAStarOptions options = {});

  std::string_view name() const override { return "improved-sparse-astar"; }
  std::vector<PlannerParameter> parameters() const override;
  PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) override;

  const ImprovedSparseAStarOptions& options() const noexcept { return options_; }

  // The stages on their own, for tests and ablation; each keeps start and goal.
  /// Stage (a): indices of the feature points of `path` (first and last always).
  static std::vector<std::size_t> feature_point_indices(std::span<const Vec3> path, double tolerance_m);
  /// Stage (b): removes redundant points in place.
  static void reject_redundant_points(const PlanningProblem& problem, std::vector<Vec3>& points);
  /// Stage (c): l_min repair and terrain-following subdivision, in place.
  static void secondary_optimisation(const PlanningProblem& problem, std::vector<Vec3>& points, bool follow_terrain,
                                     double terrain_clearance_m, double max_cost_increase = 0.002);

 private:
  /// The second plan of loose_range_factor on what is left of the budget; replaces `first`
  /// when it is certified against problem's range and cheaper.
  void replan_with_loose_range(const PlanningProblem& problem, const PlannerOptions& options, double seconds_used,
                               PlanResult& first);

  ImprovedSparseAStarOptions options_;
  SparseAStar sparse_;
};

}  // namespace uavplan
