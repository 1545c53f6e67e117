#pragma once
// A reference optimum for the global planners' cost (issue 11: "no test compares sparse /
// improved A* with a reference optimum"), computed by the test's own search so that a
// change to the library's search core cannot move the planners and their yardstick
// together.
//
// The problem it solves is a RELAXATION of the planners' one: a polyline from start to
// goal whose every leg passes the validator's safety check (segment_ok: bounds,
// clearance and lateral margin on the configuration-space map, no-fly zones, ceiling)
// and climb limit (climb_ok). The turn limit, l_min, the fillets and the range bound are
// dropped. Every path a planner may return is (up to the chords of its fillets) a path of
// the relaxation, so the relaxation's optimum J is no higher than the best a planner can
// reach. The lattice only approximates that optimum from above; docs/robustness.md
// ("Reference optimum") gives the measured gap.
#include <cstddef>
#include <vector>

#include "uavplan/planners/global_planner.hpp"

namespace uavplan::test {

struct RelaxedLattice {
  /// Horizontal node spacing, metres; nodes at start + (i h, j h) inside the map bounds.
  double horizontal_cell_m = 50.0;
  /// Vertical spacing is h tan(max climb) (a one-cell step can climb one level), at most this.
  double max_vertical_cell_m = 25.0;
  /// Altitude band of the nodes, metres above the datum (start and goal may lie outside).
  double min_altitude_m = 0.0;
  double max_altitude_m = 1000.0;
  /// Nodes this close to the goal (horizontally, in cells) try a straight leg into it.
  double goal_radius_cells = 3.0;
  /// The taut-string refinement after the search: smallest step, metres, and sweeps over
  /// the points per step size.
  double tighten_step_m = 0.05;
  int tighten_sweeps = 4;
  /// Safety stop: expansions before giving up (found = false).
  std::size_t max_expansions = 20'000'000;
};

struct RelaxedReference {
  bool found = false;
  /// The cheapest lattice path (start, lattice nodes, goal) and its J.
  std::vector<Vec3> lattice_path;
  double lattice_cost = 0.0;
  /// The lattice path with every shortcut taken that is feasible and no dearer (greedy,
  /// farthest point first), then pulled taut off the lattice: what the reference J is
  /// measured on.
  std::vector<Vec3> path;
  double cost = 0.0;
  std::size_t expansions = 0;
  std::size_t nodes = 0;
};

/// Lazy A* (an edge is checked only when its entry reaches the front) over the lattice,
/// then string pulling and the taut-string step. 16 horizontal directions (the 8
/// neighbours and the 8 knight's moves, so no direction is more than 13.3 deg from a move;
/// in open space a lattice path is then at most 2.7 % longer than straight, against 8.2 %
/// with 8 directions) times every level step the climb limit allows. Edge cost is CostModel::segment_cost, the
/// heuristic CostModel::lower_bound (admissible and consistent), so the lattice path is
/// optimal on the lattice; the taut path is no dearer than it. problem.max_range_m,
/// approach_from and depart_to are ignored.
RelaxedReference relaxed_reference_optimum(const PlanningProblem& problem, const RelaxedLattice& lattice);

}  // namespace uavplan::test
