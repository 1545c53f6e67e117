#include "uavplan/planners/planner_factory.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/grid_astar.hpp"
#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace uavplan {

namespace {

// Parameters arrive as doubles (the form parameters() reports them in, and what a Python
// keyword or a sweep hands over); these turn one into the field's own type or say why not.
struct ParameterValue {
  std::string_view planner;
  const PlannerParameter& p;

  [[noreturn]] void refuse(const std::string& why) const {
    throw InputError(std::string(planner) + " parameters", p.first, why + ", got " + std::to_string(p.second));
  }
  double real() const {
    if (!std::isfinite(p.second)) refuse("must be finite");
    return p.second;
  }
  double non_negative() const {
    if (!(real() >= 0.0)) refuse("must not be negative");
    return p.second;
  }
  bool flag() const {
    if (p.second != 0.0 && p.second != 1.0) refuse("must be 0 or 1 (off or on)");
    return p.second == 1.0;
  }
  int whole(int lo, int hi) const {
    if (!(p.second >= lo && p.second <= hi) || std::floor(p.second) != p.second) {
      refuse("must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(p.second);
  }
  /// 0 stands for "unset" (the planner's derived default), as parameters() reports it.
  std::optional<double> length_or_unset() const {
    const double v = non_negative();
    return v == 0.0 ? std::nullopt : std::optional<double>(v);
  }
};

using Setter = std::function<bool(const ParameterValue&)>;

bool set_sparse(SparseAStarOptions& o, const ParameterValue& v) {
  const std::string_view n = v.p.first;
  if (n == "heading_branches")
    o.heading_branches = v.whole(1, 63);
  else if (n == "climb_branches")
    o.climb_branches = v.whole(1, 63);
  else if (n == "step_length_m")
    o.step_length_m = v.length_or_unset();
  else if (n == "cell_xy_m")
    o.cell_xy_m = v.length_or_unset();
  else if (n == "cell_z_m")
    o.cell_z_m = v.length_or_unset();
  else if (n == "heading_bins") {
    const int bins = v.whole(0, 4096);
    o.heading_bins = bins == 0 ? std::nullopt : std::optional<int>(bins);
  } else if (n == "goal_radius_m")
    o.goal_radius_m = v.length_or_unset();
  else if (n == "obstacle_aware_heuristic")
    o.obstacle_aware_heuristic = v.flag();
  else if (n == "heuristic_weight")
    o.heuristic_weight = v.real();
  else if (n == "exhausted_retry_climb_branches")
    o.exhausted_retry_climb_branches = v.whole(0, 63);
  else if (n == "lazy_edge_checks")
    o.lazy_edge_checks = v.flag();
  else
    return false;
  return true;
}

bool set_improved(ImprovedSparseAStarOptions& o, const ParameterValue& v) {
  if (set_sparse(o.search, v)) return true;
  const std::string_view n = v.p.first;
  if (n == "extract_feature_points")
    o.extract_feature_points = v.flag();
  else if (n == "feature_tolerance_m")
    o.feature_tolerance_m = v.non_negative();
  else if (n == "reject_redundant_points")
    o.reject_redundant_points = v.flag();
  else if (n == "shortcut")
    o.shortcut = v.flag();
  else if (n == "relax_waypoints")
    o.relax_waypoints = v.flag();
  else if (n == "relaxation_initial_step_fraction")
    o.relaxation.initial_step_fraction = v.non_negative();
  else if (n == "relaxation_min_step_fraction")
    o.relaxation.min_step_fraction = v.non_negative();
  else if (n == "relaxation_max_passes")
    o.relaxation.max_passes = v.whole(0, 100000);
  else if (n == "relaxation_refinements")
    o.relaxation.refinements = v.whole(0, 100);
  else if (n == "secondary_optimisation")
    o.secondary_optimisation = v.flag();
  else if (n == "follow_terrain")
    o.follow_terrain = v.flag();
  else if (n == "terrain_clearance_m")
    o.terrain_clearance_m = v.non_negative();
  else if (n == "terrain_follow_max_cost_increase")
    o.terrain_follow_max_cost_increase = v.non_negative();
  else if (n == "loose_range_factor")
    o.loose_range_factor = v.non_negative();
  else
    return false;
  return true;
}

bool set_grid(GridAStarOptions& o, const ParameterValue& v) {
  const std::string_view n = v.p.first;
  if (n == "horizontal_cell_m")
    o.horizontal_cell_m = v.non_negative();
  else if (n == "vertical_cell_m")
    o.vertical_cell_m = v.non_negative();
  else if (n == "snap_radius_cells")
    o.snap_radius_cells = v.whole(0, 1000);
  else if (n == "prune_by_range")
    o.prune_by_range = v.flag();
  else if (n == "min_altitude_m")
    o.min_altitude_m = v.real();
  else if (n == "max_altitude_m")
    o.max_altitude_m = v.real();
  else
    return false;
  return true;
}

/// Applies every parameter, refusing an unknown name with the names the planner has.
template <class Options, class Set, class Make>
std::unique_ptr<GlobalPlanner> configured(std::string_view name, Options options,
                                          std::span<const PlannerParameter> parameters, Set set, Make make) {
  for (const PlannerParameter& p : parameters) {
    if (!set(options, ParameterValue{name, p})) {
      std::string valid;
      for (const auto& [known, value] : make(Options{})->parameters()) valid += (valid.empty() ? "" : ", ") + known;
      throw InputError(std::string(name) + " parameters", p.first,
                       "not a parameter of " + std::string(name) + " (valid: " + valid + ")");
    }
  }
  try {
    return make(std::move(options));
  } catch (const std::invalid_argument& e) {
    // The planners' own consistency checks (a relaxation step larger than its start, say).
    throw InputError(std::string(name) + " parameters", "", e.what());
  }
}

}  // namespace

std::vector<std::string> global_planner_names() {
  return {"sparse-astar", "improved-sparse-astar", "refined-sparse-astar", "grid-astar"};
}

std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name) { return make_global_planner(name, {}); }

std::unique_ptr<GlobalPlanner> make_global_planner(std::string_view name,
                                                   std::span<const PlannerParameter> parameters) {
  if (name == "sparse-astar") {
    return configured(name, SparseAStarOptions{}, parameters, set_sparse,
                      [](SparseAStarOptions o) { return std::make_unique<SparseAStar>(o); });
  }
  if (name == "improved-sparse-astar") {
    return configured(name, ImprovedSparseAStarOptions{}, parameters, set_improved,
                      [](ImprovedSparseAStarOptions o) { return std::make_unique<ImprovedSparseAStar>(o); });
  }
  if (name == "refined-sparse-astar") {
    // Overrides start from the refined configuration, not from the improved planner's defaults.
    return configured(name, refined_sparse_astar_options(), parameters, set_improved,
                      [](ImprovedSparseAStarOptions o) { return std::make_unique<RefinedSparseAStar>(o); });
  }
  if (name == "grid-astar") {
    return configured(name, GridAStarOptions{}, parameters, set_grid,
                      [](GridAStarOptions o) { return std::make_unique<GridAStar>(o); });
  }
  std::string valid;
  for (const auto& n : global_planner_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("", "planner", "unknown planner '" + std::string(name) + "' (valid: " + valid + ")");
}

}  // namespace uavplan
