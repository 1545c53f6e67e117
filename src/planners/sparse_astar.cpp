#include "uavplan/planners/sparse_astar.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <limits>

#include "uavplan/core/deadline.hpp"
#include "uavplan/planners/cost_to_go_grid.hpp"
#include "uavplan/planners/planner_support.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"
#include "uavplan/search/best_first_search.hpp"

namespace uavplan {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr int max_heading_bins = 511;
constexpr int max_branches = 63;

/// To (-pi, pi]; the search only ever adds a few fan spacings, so no fmod is needed.
double wrap_angle(double a) noexcept {
  while (a > std::numbers::pi) a -= two_pi;
  while (a <= -std::numbers::pi) a += two_pi;
  return a;
}

/// The resolved, per-query numbers the search needs; everything derived once.
struct SparseSetup {
  double step_m;
  double cell_xy_m;
  double cell_z_m;
  int heading_bins;
  double goal_radius_m;
  double heading_spacing_rad;    ///< between neighbouring fan headings
  double heading_bin_width_rad;  ///< 2 pi / heading_bins
  double base_heading_rad;       ///< the heading lattice is aligned with start -> goal
  // Per climb branch: horizontal and vertical part of one step.
  std::array<double, max_branches> climb_horizontal_m{};
  std::array<double, max_branches> climb_vertical_m{};
  int climbs = 1;
  int fan_half = 0;  ///< fan offsets are -fan_half .. +fan_half spacings
  double heuristic_weight = 1.0;
  bool lazy = false;  ///< edge checks deferred to SparseSearchProblem::accept
};

struct SparseState {
  Vec3 p;
  /// Where the edge that reached p began (start: approach_from, if any): the corner at p
  /// (fillet and pitch transition, SPEC §4.1) depends on it.
  Vec3 from;
  double heading_rad;  ///< of the edge that reached p (start: the fixed or base heading)
  double length_m;     ///< path length from the start, for the range bound
  double g;            ///< cost from the start, the same sum the core keeps
  bool free_heading;   ///< the start without approach_from: any first heading
  bool goal;
  // Lazy edge checks: whether the edge from -> p still waits for the validator, and the
  // corner at `from` it makes (with corner_from before it; none after a free start).
  bool unchecked = false;
  bool check_corner = false;
  Vec3 corner_from = Vec3::Zero();
};

/// The search problem handed to the shared A* core. Keys pack a duplicate-detection cell
/// (x, y, z, heading bin) into 64 bits; the goal has a key of its own.
class SparseSearchProblem {
 public:
  using State = SparseState;
  using Key = std::uint64_t;
  struct KeyHash {
    std::size_t operator()(Key k) const noexcept {
      // splitmix64 finaliser: packed cell keys are highly regular.
      k ^= k >> 30;
      k *= 0xbf58476d1ce4e5b9ULL;
      k ^= k >> 27;
      k *= 0x94d049bb133111ebULL;
      k ^= k >> 31;
      return static_cast<std::size_t>(k);
    }
  };
  static constexpr Key goal_key = ~Key{0};

  /// cost_to_go: nullptr, or an active grid for the heuristic and the range bound.
  SparseSearchProblem(const PlanningProblem& problem, const SparseSetup& setup, const CostToGoGrid* cost_to_go)
      : pb_(problem),
        s_(setup),
        cost_to_go_(cost_to_go),
        heuristic_scale_(setup.heuristic_weight * problem.cost.weights().length) {}

  Key key(const State& s) const noexcept { return s.goal ? goal_key : key_of(s.p, s.heading_rad); }

  double heuristic(const State& s) const noexcept {
    if (s.goal) return 0.0;
    // Every edge costs at least w1 times its 3D length (exposure is never negative), and
    // the rest of any path is at least as long as remaining_m says.
    return heuristic_scale_ * remaining_m(s.p);
  }
  bool is_goal(const State& s) const noexcept { return s.goal; }
  /// Children dropped by the range bound so far (the goal leg included).
  std::size_t range_pruned() const noexcept { return range_pruned_; }

  /// Lazy edge checks: the validator's checks of the edge that reached s, deferred from
  /// try_heading. A refused edge frees its cell for a later successor.
  bool accept(const State& s) const {
    if (!s.unchecked) return true;
    const TrajectoryValidator& v = pb_.validator;
    if (v.point_ok(s.p) && v.segment_ok(s.from, s.p) && (!s.check_corner || v.corner_ok(s.corner_from, s.from, s.p))) {
      return true;
    }
    return false;  // the core frees its cell (g = inf)
  }

  /// known_g(key): the g the core holds for a cell, NaN if none, -inf if closed (the
  /// core's own table: one lookup per child, no mirror of it here). It lets try_heading
  /// skip the checks of a child the core would drop anyway.
  template <class Emit, class KnownG>
  void expand_knowing(const State& s, Emit&& emit, KnownG&& known_g) const {
    if (s.goal) return;
    try_goal_leg(s, emit);
    if (s.free_heading) {
      for (int k = 0; k < s_.heading_bins; ++k) {
        try_heading(s, s_.base_heading_rad + k * s_.heading_bin_width_rad, emit, known_g);
      }
    } else {
      for (int k = -s_.fan_half; k <= s_.fan_half; ++k) {
        try_heading(s, s.heading_rad + k * s_.heading_spacing_rad, emit, known_g);
      }
    }
  }

 private:
  /// A lower bound on the length of any feasible path from p to the goal.
  double remaining_m(const Vec3& p) const noexcept {
    if (!cost_to_go_) return (pb_.goal - p).norm();
    // A curve's 3D length is at least the hypotenuse of its horizontal length and its net
    // height change (triangle inequality on the integrals).
    return std::hypot(cost_to_go_->lower_bound_m(p), pb_.goal.z() - p.z());
  }

  Key key_of(const Vec3& p, double heading_rad) const noexcept {
    const MapBounds& b = pb_.map.bounds();
    const auto ix = cell_index((p.x() - b.x_min_m) / s_.cell_xy_m, 20);
    const auto iy = cell_index((p.y() - b.y_min_m) / s_.cell_xy_m, 20);
    const auto iz = cell_index(p.z() / s_.cell_z_m + double(1 << 13), 14);
    // Every child's key is computed twice (here and by the core), so no library floor
    // and no integer division: rel is in (-pi, pi], so the bin before wrapping is in
    // [-bins / 2, bins / 2] and one add or subtract wraps it, as the modulo did.
    const double rel = wrap_angle(heading_rad - s_.base_heading_rad);
    std::int64_t ih = floor_to_int(rel / s_.heading_bin_width_rad + 0.5);
    if (ih < 0) ih += s_.heading_bins;
    if (ih >= s_.heading_bins) ih -= s_.heading_bins;
    return (ix << 43) | (iy << 23) | (iz << 9) | static_cast<Key>(ih);
  }

  /// floor(x) for finite x well inside the int64 range, exactly.
  static std::int64_t floor_to_int(double x) noexcept {
    const auto t = static_cast<std::int64_t>(x);  // towards zero
    return double(t) > x ? t - 1 : t;
  }

  /// clamp(floor(v), 0, 2^bits - 1): below 1 (or NaN) is cell 0, where truncation and
  /// floor agree on [0, top] and clamping makes them agree below it.
  static Key cell_index(double v, int bits) noexcept {
    const Key top = (Key{1} << bits) - 1;
    if (!(v >= 1.0)) return 0;
    return v >= double(top) ? top : static_cast<Key>(v);
  }

  template <class Emit, class KnownG>
  void try_heading(const State& s, double heading, Emit& emit, KnownG& known_g) const {
    heading = wrap_angle(heading);
    const double c = std::cos(heading);
    const double sn = std::sin(heading);
    const double length = s.length_m + s_.step_m;
    const TrajectoryValidator& v = pb_.validator;
    for (int j = 0; j < s_.climbs; ++j) {
      const double h = s_.climb_horizontal_m[j];
      const Vec3 child(s.p.x() + h * c, s.p.y() + h * sn, s.p.z() + s_.climb_vertical_m[j]);
      // The core drops a child whose cell is closed or holds a g at least as good; with the
      // cost's lower bound that is known before the sampled segment check, the bulk of
      // the work in a dense search. Then the range bound: with the cost-to-go grid it
      // costs more than the lookup (four corner distances and a hypot), and either drop
      // is a drop, so only the cost depends on the order (callgrind: 0.3-3 % of a plan).
      const double known = known_g(key_of(child, heading));
      if (s.g + pb_.cost.lower_bound(s.p, child) >= known) continue;
      if (length + remaining_m(child) > pb_.max_range_m) {
        ++range_pruned_;
        continue;
      }
      // The end point alone rejects most bad children before the sampled segment check.
      if (!s_.lazy && (!v.point_ok(child) || !v.segment_ok(s.p, child))) continue;
      // Costed at once even when lazy: queued at a lower bound of the cost instead, the
      // threats' exposure was unseen until a node was taken, and on the paper mountain the
      // refined planner's J rose by 11 % (docs/performance.md, "Lazy edge checks").
      const double edge = pb_.cost.segment_cost(s.p, child);
      const double g = s.g + edge;
      if (g >= known) continue;
      // The fillet and pitch transition at s.p towards this child must be flyable too.
      // Checked last, as the dearest rule: near threats the exact cost drops a third of
      // the children its lower bound kept, and whether a child is dropped does not depend
      // on the order of the tests.
      if (!s_.lazy && !s.free_heading && !v.corner_ok(s.from, s.p, child)) continue;
      emit(State{child, s.p, heading, length, g, false, false, s_.lazy, !s.free_heading, s.from}, edge);
    }
  }

  template <class Emit>
  void try_goal_leg(const State& s, Emit& emit) const {
    const Vec3& g = pb_.goal;
    const double leg = (g - s.p).norm();
    if (leg > s_.goal_radius_m) return;
    if (s.length_m + leg > pb_.max_range_m) {
      ++range_pruned_;
      return;
    }
    const TrajectoryValidator& v = pb_.validator;
    if (!v.climb_ok(s.p, g)) return;
    if (!s.free_heading && !v.corner_ok(s.from, s.p, g)) return;
    if (pb_.depart_to && !v.corner_ok(s.p, g, *pb_.depart_to)) return;
    if (!v.segment_ok(s.p, g)) return;
    const double heading = std::atan2(g.y() - s.p.y(), g.x() - s.p.x());
    const double edge = pb_.cost.segment_cost(s.p, g);
    emit(State{g, s.p, heading, s.length_m + leg, s.g + edge, false, true}, edge);
  }

  const PlanningProblem& pb_;
  const SparseSetup& s_;
  const CostToGoGrid* cost_to_go_;
  double heuristic_scale_;  ///< w x w1: the heuristic is this times a length bound
  // The core holds its problem const; the count is a statistic the search never reads.
  mutable std::size_t range_pruned_ = 0;
};

void check_options(const SparseAStarOptions& o) {
  auto odd = [](int n) { return n >= 1 && n <= max_branches && n % 2 == 1; };
  if (!odd(o.heading_branches)) { throw std::invalid_argument("sparse A*: heading_branches must be odd, in [1, 63]"); }
  if (!odd(o.climb_branches)) { throw std::invalid_argument("sparse A*: climb_branches must be odd, in [1, 63]"); }
  if (o.exhausted_retry_climb_branches != 0 && !odd(o.exhausted_retry_climb_branches)) {
    throw std::invalid_argument("sparse A*: exhausted_retry_climb_branches must be 0 or odd, in [1, 63]");
  }
  auto positive = [](const std::optional<double>& v) { return !v || (*v > 0 && std::isfinite(*v)); };
  if (!positive(o.step_length_m) || !positive(o.cell_xy_m) || !positive(o.goal_radius_m) || !positive(o.cell_z_m) ||
      !positive(o.max_fan_turn_rad) || !positive(o.max_fan_climb_rad)) {
    throw std::invalid_argument("sparse A*: lengths must be positive and finite");
  }
  if (!(o.heuristic_weight >= 1.0 && std::isfinite(o.heuristic_weight))) {
    throw std::invalid_argument("sparse A*: heuristic_weight must be finite and >= 1");
  }
  if (o.heading_bins && (*o.heading_bins < 1 || *o.heading_bins > max_heading_bins)) {
    throw std::invalid_argument("sparse A*: heading_bins must be in [1, 511]");
  }
}

/// The fan's widest turn and climb: the options', never wider than the vehicle's.
double fan_turn_rad(const SparseAStarOptions& o, const VehicleLimits& lim) {
  return std::min(lim.max_turn_rad, o.max_fan_turn_rad.value_or(lim.max_turn_rad));
}
double fan_climb_rad(const SparseAStarOptions& o, const VehicleLimits& lim) {
  return std::min(lim.max_climb_rad, o.max_fan_climb_rad.value_or(lim.max_climb_rad));
}

SparseSetup make_setup(const SparseAStarOptions& o, const PlanningProblem& pb) {
  SparseSetup s;
  const VehicleLimits& lim = pb.vehicle;
  s.step_m = o.step_length_m.value_or(lim.min_leg_length_m);
  if (!(s.step_m > 0.0)) throw std::invalid_argument("sparse A*: step length must be positive");
  s.cell_xy_m = o.cell_xy_m.value_or(s.step_m);
  s.cell_z_m = o.cell_z_m.value_or(0.5 * s.step_m);
  s.goal_radius_m = o.goal_radius_m.value_or(1.5 * s.step_m);
  s.fan_half = (o.heading_branches - 1) / 2;
  const double fan_turn = fan_turn_rad(o, lim);
  const double fan_climb = fan_climb_rad(o, lim);
  s.heading_spacing_rad = s.fan_half > 0 ? fan_turn / s.fan_half : two_pi / 36.0;
  s.heading_bins = o.heading_bins.value_or(
      std::clamp(static_cast<int>(std::lround(two_pi / s.heading_spacing_rad)), 1, max_heading_bins));
  s.heading_bin_width_rad = two_pi / s.heading_bins;
  s.base_heading_rad = std::atan2(pb.goal.y() - pb.start.y(), pb.goal.x() - pb.start.x());
  s.climbs = o.climb_branches;
  s.heuristic_weight = o.heuristic_weight;
  s.lazy = o.lazy_edge_checks;
  const int climb_half = (o.climb_branches - 1) / 2;
  for (int j = 0; j < s.climbs; ++j) {
    const double phi = climb_half > 0 ? fan_climb * double(j - climb_half) / climb_half : 0.0;
    s.climb_horizontal_m[j] = s.step_m * std::cos(phi);
    s.climb_vertical_m[j] = s.step_m * std::sin(phi);
  }
  return s;
}

std::string format_m(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.0f m", v);
  return buf;
}

/// One search on the lattice `lattice` describes; adds the children it dropped by the range
/// bound to `range_pruned`.
SearchResult<SparseState> search_lattice(const PlanningProblem& problem, const SparseAStarOptions& lattice,
                                         const CostToGoGrid* cost_to_go, const SearchLimits& limits,
                                         BestFirstSearch<SparseSearchProblem>& search, std::size_t& range_pruned) {
  const SparseSetup setup = make_setup(lattice, problem);
  const SparseSearchProblem search_problem(problem, setup, cost_to_go);
  SparseState start{problem.start, problem.start, setup.base_heading_rad, 0.0, 0.0, true, false};
  if (problem.approach_from) {
    start.from = *problem.approach_from;
    const Vec2 d = horizontal(problem.start) - horizontal(*problem.approach_from);
    if (d.norm() > 1e-9) {
      start.heading_rad = std::atan2(d.y(), d.x());
      start.free_heading = false;
    }
  }
  auto found = search.run(search_problem, start, limits);
  range_pruned += search_problem.range_pruned();
  return found;
}

/// The straight flight start -> goal, certified by the validator: every rule of SPEC §4 on
/// the two-waypoint path, the range, and the corners to approach_from and depart_to.
bool direct_flight_certified(const PlanningProblem& pb) {
  const TrajectoryValidator& v = pb.validator;
  if ((pb.goal - pb.start).norm() > pb.max_range_m) return false;
  if (pb.approach_from && !v.corner_ok(*pb.approach_from, pb.start, pb.goal)) return false;
  if (pb.depart_to && !v.corner_ok(pb.start, pb.goal, *pb.depart_to)) return false;
  const std::vector<Vec3> points{pb.start, pb.goal};
  return v.screen(points, pb.max_range_m).feasible();
}

/// The largest turn whose fillet, at `radius_m`, fits in half a leg of `leg_m`: what
/// corner_ok's half-leg rule lets a lattice of equal steps fly.
double fitting_turn_rad(double leg_m, double radius_m) {
  return radius_m > 0.0 ? 2.0 * std::atan(0.5 * leg_m / radius_m) : std::numbers::pi;
}

/// The searches after an exhausted one, in order (each runs only if the one before was
/// exhausted too).
std::vector<SparseAStarOptions> exhausted_retries(const SparseAStarOptions& o, const PlanningProblem& pb) {
  std::vector<SparseAStarOptions> out;
  SparseAStarOptions next = o;
  if (o.lazy_edge_checks) {  // a lazy search may miss a path the eager one finds
    next.lazy_edge_checks = false;
    out.push_back(next);
  }
  if (o.exhausted_retry_climb_branches > o.climb_branches) {
    next.climb_branches = o.exhausted_retry_climb_branches;
    out.push_back(next);
  }
  if (!o.exhausted_refinement) return out;
  const double step = o.step_length_m.value_or(pb.vehicle.min_leg_length_m);
  const TurnRadii radii = pb.vehicle.turn_radii();
  const double turn = fan_turn_rad(o, pb.vehicle);
  const double climb = fan_climb_rad(o, pb.vehicle);
  const int fan_half = (o.heading_branches - 1) / 2;
  const int climb_half = (next.climb_branches - 1) / 2;
  // Longer steps first, the cheap lattice: long enough that the fan's first turn and
  // climb change fit in half a leg (5 % inside the half-leg rule, for the corner's own
  // rounding), and a fortieth of the way at least, so a short l_min on a wide map does
  // not make the lattice millions of nodes. Legs only have to be at least l_min long.
  const double spacing = fan_half > 0 ? turn / fan_half : 0.0;
  const double climb_spacing = climb_half > 0 ? climb / climb_half : 0.0;
  const double fit_step = std::max(2.0 * radii.horizontal_m * std::tan(0.5 * spacing),
                                   2.0 * radii.vertical_m * std::tan(0.5 * climb_spacing)) /
                          0.95;
  const double long_step = std::max(fit_step, (pb.goal - pb.start).norm() / 40.0);
  if (long_step > 1.5 * step) {
    SparseAStarOptions coarse = next;
    coarse.step_length_m = long_step;
    coarse.cell_xy_m.reset();
    coarse.cell_z_m.reset();
    coarse.goal_radius_m.reset();
    out.push_back(coarse);
  }
  // At the step itself, the fan narrowed to the turns and climb changes that fit.
  const double turn_fit = 0.95 * fitting_turn_rad(step, radii.horizontal_m);
  const double climb_fit = 0.95 * fitting_turn_rad(step, radii.vertical_m);
  if (turn_fit < turn || climb_fit < climb) {
    next.max_fan_turn_rad = std::min(turn, turn_fit);
    next.max_fan_climb_rad = std::min(climb, climb_fit);
    out.push_back(next);
  }
  // Then twice the headings: a gap between two of the fan's rays.
  if (next.heading_branches < max_branches) {
    next.heading_branches = std::min(max_branches, 2 * next.heading_branches + 1);
    next.heading_bins.reset();
    out.push_back(next);
  }
  return out;
}

/// The searches after every retry and the partial finish found nothing (issue 34: "no
/// path" only after a finer lattice and another planner failed too), in order. Another
/// planner's search first: the refined planner's (the cost-to-go heuristic, weighted A*,
/// 9 climbs) for the paper's lattice, the paper's for the refined one; a different order
/// of expansion keeps other states in the merged cells, and other climbs. Then the finest
/// lattice: twice the headings and bins, the finer climbs, cells half as wide and tall,
/// with the cost-to-go heuristic, so that where the grid proves the goal out of reach it
/// costs nothing.
std::vector<SparseAStarOptions> last_resorts(const SparseAStarOptions& o, const PlanningProblem& pb) {
  std::vector<SparseAStarOptions> out;
  SparseAStarOptions other = o.obstacle_aware_heuristic ? SparseAStarOptions{} : refined_sparse_astar_options().search;
  // The caller's geometry stays; only the search's order and climbs change.
  other.step_length_m = o.step_length_m;
  other.cell_xy_m = o.cell_xy_m;
  other.cell_z_m = o.cell_z_m;
  other.heading_bins = o.heading_bins;
  other.goal_radius_m = o.goal_radius_m;
  other.max_fan_turn_rad = o.max_fan_turn_rad;
  other.max_fan_climb_rad = o.max_fan_climb_rad;
  other.heading_branches = o.heading_branches;
  other.lazy_edge_checks = false;
  out.push_back(other);

  SparseAStarOptions fine = o;
  const double step = o.step_length_m.value_or(pb.vehicle.min_leg_length_m);
  fine.lazy_edge_checks = false;
  fine.obstacle_aware_heuristic = true;
  fine.heuristic_weight = 1.0;
  fine.climb_branches = std::max(o.climb_branches, o.exhausted_retry_climb_branches);
  fine.heading_branches = std::min(max_branches, 2 * o.heading_branches + 1);
  const TurnRadii radii = pb.vehicle.turn_radii();
  const double turn_fit = 0.95 * fitting_turn_rad(step, radii.horizontal_m);
  const double climb_fit = 0.95 * fitting_turn_rad(step, radii.vertical_m);
  const double turn = std::min(fan_turn_rad(o, pb.vehicle), turn_fit);
  fine.max_fan_turn_rad = turn;
  fine.max_fan_climb_rad = std::min(fan_climb_rad(o, pb.vehicle), climb_fit);
  const int fan_half = (fine.heading_branches - 1) / 2;
  const double spacing = fan_half > 0 ? turn / fan_half : two_pi / 36.0;
  fine.heading_bins = std::clamp(static_cast<int>(std::lround(2.0 * two_pi / spacing)), 1, max_heading_bins);
  fine.cell_xy_m = 0.5 * o.cell_xy_m.value_or(step);
  fine.cell_z_m = 0.5 * o.cell_z_m.value_or(0.5 * step);
  out.push_back(fine);
  return out;
}

/// "7 headings x 5 climbs", with the fan's width when it is not the vehicle's.
std::string lattice_name(const SparseAStarOptions& o) {
  std::string name = std::to_string(o.heading_branches) + " headings x " + std::to_string(o.climb_branches) + " climbs";
  char buf[64];
  if (o.step_length_m) {
    std::snprintf(buf, sizeof buf, " at %.0f m steps", *o.step_length_m);
    name += buf;
  }
  if (o.max_fan_turn_rad) {
    std::snprintf(buf, sizeof buf, " within +-%.1f deg", *o.max_fan_turn_rad * 180.0 / std::numbers::pi);
    name += buf;
  }
  if (o.cell_xy_m) {
    std::snprintf(buf, sizeof buf, " in %.0f m cells", *o.cell_xy_m);
    name += buf;
  }
  if (o.heuristic_weight != 1.0) {
    std::snprintf(buf, sizeof buf, ", weight %.2g", o.heuristic_weight);
    name += buf;
  }
  if (o.obstacle_aware_heuristic) name += ", cost-to-go heuristic";
  if (o.lazy_edge_checks) name += ", lazy";
  return name;
}

std::string describe_tries(const std::vector<std::string>& tried, const SearchStats& stats) {
  std::string out = std::to_string(stats.expanded) + " expansions";
  if (tried.size() > 1) out += " in " + std::to_string(tried.size()) + " searches";
  out += ": ";
  for (std::size_t i = 0; i < tried.size(); ++i) out += (i ? "; " : "") + tried[i];
  return out;
}

/// The best partial path, finished by a straight leg into the goal from the last of its
/// states that can take one under the goal leg's own rules (range, climb, the corner, the
/// departure, clearance); empty when none can.
std::vector<Vec3> finish_partial(const PlanningProblem& pb, const std::vector<SparseState>& partial) {
  const TrajectoryValidator& v = pb.validator;
  // At most 64 states, evenly back from the end: each try checks a leg that may cross the
  // whole map, so a long partial path must not cost hundreds of them.
  const std::size_t stride = std::max<std::size_t>(1, partial.size() / 64);
  for (std::size_t i = partial.size(); i-- > 0;) {
    if ((partial.size() - 1 - i) % stride != 0 && i != 0) continue;
    const SparseState& st = partial[i];
    if (st.goal) continue;
    const double leg = (pb.goal - st.p).norm();
    if (st.length_m + leg > pb.max_range_m || !v.climb_ok(st.p, pb.goal)) continue;
    if (i > 0 && !st.free_heading && !v.corner_ok(st.from, st.p, pb.goal)) continue;
    if (i == 0 && pb.approach_from && !v.corner_ok(*pb.approach_from, st.p, pb.goal)) continue;
    if (pb.depart_to && !v.corner_ok(st.p, pb.goal, *pb.depart_to)) continue;
    if (!v.segment_ok(st.p, pb.goal)) continue;
    std::vector<Vec3> points;
    points.reserve(i + 2);
    for (std::size_t k = 0; k <= i; ++k) points.push_back(partial[k].p);
    points.push_back(pb.goal);
    // The validator has the last word: the whole path, not only the new leg.
    if (v.screen(points, pb.max_range_m).feasible()) return points;
  }
  return {};
}

}  // namespace

struct SparseAStar::Workspace {
  BestFirstSearch<SparseSearchProblem> search;
  CostToGoGrid cost_to_go;
};

SparseAStar::SparseAStar(SparseAStarOptions options) : options_(options), workspace_(std::make_unique<Workspace>()) {
  check_options(options_);
}
SparseAStar::~SparseAStar() = default;
SparseAStar::SparseAStar(SparseAStar&&) noexcept = default;
SparseAStar& SparseAStar::operator=(SparseAStar&&) noexcept = default;

std::vector<PlannerParameter> SparseAStar::parameters() const {
  const auto& o = options_;
  return {{"heading_branches", double(o.heading_branches)},
          {"climb_branches", double(o.climb_branches)},
          {"step_length_m", o.step_length_m.value_or(0.0)},
          {"cell_xy_m", o.cell_xy_m.value_or(0.0)},
          {"cell_z_m", o.cell_z_m.value_or(0.0)},
          {"heading_bins", double(o.heading_bins.value_or(0))},
          {"goal_radius_m", o.goal_radius_m.value_or(0.0)},
          {"obstacle_aware_heuristic", o.obstacle_aware_heuristic ? 1.0 : 0.0},
          {"heuristic_weight", o.heuristic_weight},
          {"exhausted_retry_climb_branches", double(o.exhausted_retry_climb_branches)},
          {"lazy_edge_checks", o.lazy_edge_checks ? 1.0 : 0.0}};
}

PlanResult SparseAStar::plan(const PlanningProblem& problem, const PlannerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  auto finish = [&](std::vector<Vec3> points) {
    finish_plan_result(problem, std::move(points), result);
    result.stats.wall_time_s = seconds_since(t0);
    return std::move(result);
  };
  if (!check_endpoints(problem, result)) return finish({});

  // The cheapest certain answer first: the straight flight, when it is certified.
  std::optional<double> direct_cost;
  if (options_.try_direct_flight && direct_flight_certified(problem)) {
    direct_cost = problem.cost.segment_cost(problem.start, problem.goal);
    // No exposure: J is the heuristic's own lower bound, so no path is cheaper.
    if (*direct_cost <= problem.cost.lower_bound(problem.start, problem.goal) * (1.0 + 1e-12)) {
      result.status = PlanStatus::Success;
      result.reason = "the direct flight is certified and has no exposure: no path is cheaper";
      return finish({problem.start, problem.goal});
    }
  }

  // h is w1 x a length bound: admissible only with w1 >= 0 and w2 >= 0. The grid is built
  // once per plan, when the first search that asks for it runs.
  const CostWeights& w = problem.cost.weights();
  bool grid_built = false;
  auto grid_for = [&](const SparseAStarOptions& lattice) -> const CostToGoGrid* {
    if (!lattice.obstacle_aware_heuristic || !(w.length > 0.0 && w.exposure >= 0.0)) return nullptr;
    if (!grid_built) {
      workspace_->cost_to_go.build(problem);
      grid_built = true;
    }
    return workspace_->cost_to_go.active() ? &workspace_->cost_to_go : nullptr;
  };
  const CostToGoGrid* cost_to_go = grid_for(options_);
  auto seconds_left = [&] { return options.time_budget_s - seconds_since(t0); };
  // The budget is the whole call's: the endpoint checks and the heuristic's grid come off
  // it too (a tiny budget used to leave the search a microsecond of its own, and a fast
  // machine could expand 256 nodes in it before the clock was read).
  SearchLimits limits;
  limits.max_expansions = options.node_budget;
  limits.max_seconds = seconds_left();
  limits.stop = options.stop;
  std::size_t range_pruned = 0;
  auto found = search_lattice(problem, options_, cost_to_go, limits, workspace_->search, range_pruned);
  std::vector<std::vector<SparseState>> partials;
  if (!found.closest_path.empty()) partials.push_back(found.closest_path);
  // Further searches after an exhausted one (lazy -> eager, the finer climb fan, the fan
  // fitted to the step, finer headings): what the searches before used comes off both
  // budgets, so together they stay within what the caller gave, and the statistics add
  // up. A later search that runs out of budget leaves the answer at the exhausted one's:
  // callers treat "no path" and "out of budget" differently (a hold turns back at once
  // only on no path), and a search cut short proves nothing either way.
  std::vector<std::string> tried{lattice_name(options_)};
  bool later_cut_short = false;
  auto search_again = [&](const SparseAStarOptions& lattice) {
    SearchLimits rest = limits;
    rest.max_expansions -= std::min(rest.max_expansions, found.stats.expanded);
    rest.max_seconds = seconds_left();
    auto next = search_lattice(problem, lattice, grid_for(lattice), rest, workspace_->search, range_pruned);
    tried.push_back(lattice_name(lattice));
    if (!next.closest_path.empty()) partials.push_back(std::move(next.closest_path));
    next.stats.expanded += found.stats.expanded;
    next.stats.generated += found.stats.generated;
    next.stats.refused += found.stats.refused;
    next.stats.open_peak = std::max(next.stats.open_peak, found.stats.open_peak);
    const bool budget = next.status == SearchStatus::NodeBudget ||
                        (next.status == SearchStatus::TimeBudget && !options.stop.stop_requested());
    if (budget) {
      later_cut_short = true;
      found.stats = next.stats;
    } else {
      found = std::move(next);
    }
  };
  for (const SparseAStarOptions& lattice : exhausted_retries(options_, problem)) {
    if (found.status != SearchStatus::Exhausted || later_cut_short) break;
    search_again(lattice);
  }
  // The statistics and status of the last search, counted over every search run.
  auto take_found = [&] {
    result.stats.nodes_expanded = found.stats.expanded;
    result.stats.nodes_generated = found.stats.generated;
    result.stats.nodes_refused = found.stats.refused;
    result.stats.nodes_range_pruned = range_pruned;
    result.stats.open_peak = found.stats.open_peak;
    result.status = to_plan_status(found.status);
  };
  take_found();

  std::vector<Vec3> points;
  if (found.status == SearchStatus::Found) {
    points.reserve(found.path.size());
    for (const SparseState& st : found.path) points.push_back(st.p);
    if (tried.size() > 1) {
      result.reason = "found by the last of " + std::to_string(tried.size()) +
                      " searches, the ones before exhausted (" + describe_tries(tried, found.stats) + ")";
    }
    if (direct_cost && *direct_cost <= found.cost) {
      result.reason = "the direct flight is certified and no dearer than the lattice's path";
      points = {problem.start, problem.goal};
    }
    return finish(std::move(points));
  }
  if (direct_cost) {
    result.status = PlanStatus::Success;
    result.reason =
        "the direct flight is certified; the lattice found no path (" + describe_tries(tried, found.stats) + ")";
    return finish({problem.start, problem.goal});
  }
  // The best partial paths finished by a straight leg into the goal.
  if (!options.stop.stop_requested() && options_.exhausted_refinement) {
    for (auto it = partials.rbegin(); it != partials.rend(); ++it) {
      if (points = finish_partial(problem, *it); !points.empty()) break;
    }
    if (!points.empty()) {
      result.status = PlanStatus::Success;
      result.reason = "the best partial path of the lattice, finished by a straight leg into the goal (" +
                      describe_tries(tried, found.stats) + ")";
      return finish(std::move(points));
    }
  }
  // The last resorts: another planner's search, then the finest lattice.
  if (options_.exhausted_refinement && options.last_resorts) {
    for (const SparseAStarOptions& lattice : last_resorts(options_, problem)) {
      if (found.status != SearchStatus::Exhausted || later_cut_short || options.stop.stop_requested()) break;
      search_again(lattice);
    }
    take_found();
    if (found.status == SearchStatus::Found) {
      points.clear();
      for (const SparseState& st : found.path) points.push_back(st.p);
      result.reason = "found by the last resort, after every lattice before it and the partial finish failed (" +
                      describe_tries(tried, found.stats) + ")";
      return finish(std::move(points));
    }
  }
  switch (found.status) {
    case SearchStatus::Found: break;
    case SearchStatus::Exhausted: {
      // The lattice (steps of l_min, the heading fan, one node per cell and heading) is
      // not every path: a narrow passage can lie between its nodes, so this is not a proof
      // that no feasible path exists (docs/performance.md, "Random start/goal pairs").
      std::string searched = describe_tries(tried, found.stats);
      if (later_cut_short) searched += ", the last of which ran out of budget";
      result.reason =
          "no path on the search lattice: every lattice route within l_max = " + format_m(problem.max_range_m) +
          " breaks a constraint (search space exhausted after " + searched +
          "); the direct flight is not certified and no partial path ends in a "
          "certified straight leg into the goal";
      break;
    }
    case SearchStatus::NodeBudget:
      result.reason =
          "node budget of " + std::to_string(options.node_budget) + " expansions exhausted before reaching the goal";
      break;
    case SearchStatus::TimeBudget:
      result.reason = options.stop.stop_requested() ? std::string("stopped on request before reaching the goal")
                                                    : "time budget of " + std::to_string(options.time_budget_s) +
                                                          " s exhausted before reaching the goal";
      break;
  }
  return finish({});
}

}  // namespace uavplan
