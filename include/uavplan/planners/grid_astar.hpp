#pragma once
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "uavplan/planners/global_planner.hpp"

namespace uavplan {

struct GridAStarOptions {
  /// Horizontal lattice spacing (x and y), metres; 0 means the map's resolution.
  double horizontal_cell_m = 0.0;
  /// Vertical lattice spacing, metres; 0 means automatic: min(50 m, horizontal cell x
  /// tan(max climb)), so that one horizontal step can climb one level.
  double vertical_cell_m = 0.0;
  /// Altitude band of the lattice, metres above the datum. Without a value the band runs
  /// from the lowest obstacle height plus h_min to the ceiling (or, with no ceiling, to the
  /// highest obstacle plus h_min and one vertical cell); start and goal altitudes are
  /// always inside it.
  std::optional<double> min_altitude_m;
  std::optional<double> max_altitude_m;
  /// How many cells around the start (goal) are tried for the lattice node the first
  /// (last) leg joins; the nearest node with a feasible leg wins.
  int snap_radius_cells = 3;
  /// Prune nodes with g_length + |node - goal| > l_max (the range bound of eq. 4).
  bool prune_by_range = true;
  /// Largest lattice accepted, in nodes (memory: about 1 byte per node plus the search).
  double max_lattice_nodes = 1.0e8;
};

/// 3D grid A* on the terrain map: the optimality reference for the sparse planners.
///
/// Lattice nodes sit at horizontal cell centres (cells of horizontal_cell_m tiling the map
/// from its lower-left corner) and at altitudes min_altitude + k * vertical_cell_m. Edges
/// join the 26 neighbours of a node; an edge exists when TrajectoryValidator::segment_ok
/// and climb_ok accept it, and costs CostModel::segment_cost (eq. 13). The heuristic is
/// CostModel::lower_bound, so the result is optimal on the lattice. The exact start and
/// goal join the lattice through their nearest node with a feasible leg.
///
/// Relaxation: the turn limit (eq. 6) and the minimum leg length (eq. 3) are NOT enforced.
/// The path (collinear lattice steps merged) goes through the validator like every
/// planner's, so those violations appear in the verdict. The range bound uses the length
/// of the cheapest path to a node, like the sparse planners.
class GridAStar final : public GlobalPlanner {
 public:
  /// Throws InputError for a non-positive cell size or a negative snap radius.
  explicit GridAStar(GridAStarOptions options = {});
  ~GridAStar() override;
  GridAStar(GridAStar&&) noexcept;
  GridAStar& operator=(GridAStar&&) noexcept;

  std::string_view name() const override { return "grid-astar"; }
  std::vector<PlannerParameter> parameters() const override;
  /// Throws InputError when the lattice would exceed max_lattice_nodes.
  PlanResult plan(const PlanningProblem& problem, const PlannerOptions& options) override;

  const GridAStarOptions& options() const noexcept { return options_; }

 private:
  struct Workspace;
  GridAStarOptions options_;
  std::unique_ptr<Workspace> workspace_;  // search memory kept between plan() calls
};

}  // namespace uavplan
