#include "uavplan/planners/grid_astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "uavplan/core/deadline.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/planner_support.hpp"
#include "uavplan/search/best_first_search.hpp"
#include "uavplan/search/lattice26.hpp"

namespace uavplan {

namespace {

constexpr const char* options_source = "grid-astar options";

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// Where lattice cells are in the local frame.
struct LatticeGeometry {
  double x0 = 0.0, y0 = 0.0, z0 = 0.0;  // position of cell (0, 0, 0)
  double h = 1.0;                       // horizontal spacing
  double v = 1.0;                       // vertical spacing
  LatticeExtent extent;

  Vec3 position(const LatticeCell& c) const noexcept { return Vec3(x0 + h * c.x, y0 + h * c.y, z0 + v * c.z); }
  /// The cell whose node is nearest to p (clamped into the lattice).
  LatticeCell nearest(const Vec3& p) const noexcept {
    const auto clamp = [](double t, std::int32_t n) {
      return std::int32_t(std::clamp(std::lround(t), 0L, long(n) - 1));
    };
    return {clamp((p.x() - x0) / h, extent.nx), clamp((p.y() - y0) / h, extent.ny), clamp((p.z() - z0) / v, extent.nz)};
  }
};

/// The terrain rules as a lattice policy: nodes must pass point_ok (memoised, since every
/// node is looked at from up to 26 neighbours), edges segment_ok and climb_ok, the range
/// bound prunes, and the cost and heuristic are the CostModel's.
class TerrainLatticePolicy {
 public:
  TerrainLatticePolicy(const LatticeGeometry& geo, const PlanningProblem& problem, std::vector<std::uint8_t>& node_memo,
                       bool prune_by_range)
      : geo_(geo), problem_(problem), node_memo_(node_memo), prune_(prune_by_range) {}

  std::uint32_t allowed_moves(const LatticeCell& c) const {
    std::uint32_t allowed = 0;
    for (std::size_t m = 0; m < lattice_move_count; ++m) {
      const LatticeCell n = step(c, lattice_moves[m]);
      if (geo_.extent.contains(n) && node_ok(n)) allowed |= std::uint32_t(1) << m;
    }
    return allowed;
  }

  std::optional<LatticeEdge> edge(const LatticeState& from, const LatticeCell& to, std::size_t /*move*/) const {
    const Vec3 a = geo_.position(from.cell);
    const Vec3 b = geo_.position(to);
    const double len = (b - a).norm();
    if (prune_ && from.length_m + len + (problem_.goal - b).norm() > problem_.max_range_m) { return std::nullopt; }
    if (!problem_.validator.climb_ok(a, b) || !problem_.validator.segment_ok(a, b)) { return std::nullopt; }
    return LatticeEdge{problem_.cost.segment_cost(a, b), len};
  }

  double heuristic(const LatticeCell& c, const LatticeCell& goal) const {
    return problem_.cost.lower_bound(geo_.position(c), geo_.position(goal));
  }

  bool node_ok(const LatticeCell& c) const {
    // The memo is shared scratch owned by the planner: 0 unknown, 1 feasible, 2 not.
    std::uint8_t& memo = node_memo_[geo_.extent.index(c)];
    if (memo == 0) memo = problem_.validator.point_ok(geo_.position(c)) ? 1 : 2;
    return memo == 1;
  }

 private:
  const LatticeGeometry& geo_;
  const PlanningProblem& problem_;
  std::vector<std::uint8_t>& node_memo_;
  bool prune_;
};

using TerrainProblem = Lattice26Problem<TerrainLatticePolicy>;

/// Collinear consecutive lattice steps become one segment: same geometry, fewer
/// waypoints (and fewer, honest, l_min reports from the validator).
std::vector<Vec3> merge_collinear(const std::vector<Vec3>& points) {
  std::vector<Vec3> out;
  for (const Vec3& p : points) {
    if (!out.empty() && (p - out.back()).norm() < 1e-9) continue;
    if (out.size() >= 2) {
      const Vec3 u = out.back() - out[out.size() - 2];
      const Vec3 w = p - out.back();
      if (u.cross(w).norm() <= 1e-9 * u.norm() * w.norm() && u.dot(w) > 0.0) {
        out.back() = p;
        continue;
      }
    }
    out.push_back(p);
  }
  return out;
}

/// String pulling: from each kept point, the farthest later point reachable by one safe,
/// climb-limited straight leg is kept next. The lattice's 45-degree staircase becomes
/// long legs that can hold the fillets of SPEC §4.1; the turns that remain are the
/// lattice's (the verdict reports those beyond the limit).
std::vector<Vec3> pull_string(const TrajectoryValidator& v, const std::vector<Vec3>& points) {
  if (points.size() <= 2) return points;
  std::vector<Vec3> out{points.front()};
  std::size_t i = 0;
  while (i + 1 < points.size()) {
    std::size_t j = i + 1;
    while (j + 1 < points.size() && v.climb_ok(points[i], points[j + 1]) && v.segment_ok(points[i], points[j + 1])) {
      ++j;
    }
    out.push_back(points[j]);
    i = j;
  }
  return out;
}

}  // namespace

struct GridAStar::Workspace {
  std::vector<std::uint8_t> node_memo;
  BestFirstSearch<TerrainProblem> search;
};

GridAStar::GridAStar(GridAStarOptions options) : options_(options), workspace_(std::make_unique<Workspace>()) {
  if (!(options_.horizontal_cell_m >= 0.0) || !std::isfinite(options_.horizontal_cell_m)) {
    throw InputError(options_source, "horizontal_cell_m", "must be positive (or 0 for the map resolution)");
  }
  if (!(options_.vertical_cell_m >= 0.0) || !std::isfinite(options_.vertical_cell_m)) {
    throw InputError(options_source, "vertical_cell_m", "must be positive (or 0 for automatic)");
  }
  if (options_.snap_radius_cells < 0) { throw InputError(options_source, "snap_radius_cells", "must not be negative"); }
  if (options_.min_altitude_m && options_.max_altitude_m && *options_.min_altitude_m > *options_.max_altitude_m) {
    throw InputError(options_source, "min_altitude_m", "is above max_altitude_m");
  }
}

GridAStar::~GridAStar() = default;
GridAStar::GridAStar(GridAStar&&) noexcept = default;
GridAStar& GridAStar::operator=(GridAStar&&) noexcept = default;

std::vector<PlannerParameter> GridAStar::parameters() const {
  std::vector<PlannerParameter> p = {
      {"horizontal_cell_m", options_.horizontal_cell_m},
      {"vertical_cell_m", options_.vertical_cell_m},
      {"snap_radius_cells", double(options_.snap_radius_cells)},
      {"prune_by_range", options_.prune_by_range ? 1.0 : 0.0},
  };
  if (options_.min_altitude_m) p.emplace_back("min_altitude_m", *options_.min_altitude_m);
  if (options_.max_altitude_m) p.emplace_back("max_altitude_m", *options_.max_altitude_m);
  return p;
}

namespace {

/// The lattice for a problem: horizontal cell centres over the map, and the altitude band.
LatticeGeometry make_geometry(const PlanningProblem& problem, const GridAStarOptions& o) {
  const MapQuery& map = problem.map;
  const MapBounds& b = map.bounds();
  LatticeGeometry geo;
  geo.h = o.horizontal_cell_m > 0.0 ? o.horizontal_cell_m : map.resolution_m();
  // Automatic: at most 50 m, and small enough that a face move (one horizontal cell) may
  // climb one level within the climb limit; otherwise a fine horizontal lattice (a city at
  // 10 m) could never change altitude at all.
  geo.v = o.vertical_cell_m > 0.0 ? o.vertical_cell_m : std::min(50.0, geo.h * std::tan(problem.vehicle.max_climb_rad));
  const double nx = std::max(1.0, std::floor(b.width_m() / geo.h + 1e-9));
  const double ny = std::max(1.0, std::floor(b.depth_m() / geo.h + 1e-9));
  // Centre the cells so the outer nodes keep the same margin to both edges.
  geo.x0 = b.x_min_m + 0.5 * (b.width_m() - (nx - 1.0) * geo.h);
  geo.y0 = b.y_min_m + 0.5 * (b.depth_m() - (ny - 1.0) * geo.h);
  // Before the ground scan below, which visits every column: a tiny cell would never end.
  if (!(nx * ny <= o.max_lattice_nodes)) {
    throw InputError(options_source, "horizontal_cell_m",
                     "the lattice would have " + fmt("%.3g", nx * ny) + " columns, more than " +
                         fmt("%.3g", o.max_lattice_nodes) + " nodes; use larger cells");
  }

  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  double ground_hi = -lo;
  if (!o.min_altitude_m || !o.max_altitude_m) {
    for (double j = 0; j < ny; ++j) {
      for (double i = 0; i < nx; ++i) {
        const double x = geo.x0 + geo.h * i;
        const double y = geo.y0 + geo.h * j;
        const double z = map.obstacle_height_m(x, y);
        lo = std::min(lo, z);
        hi = std::max(hi, z);
        ground_hi = std::max(ground_hi, map.ground_height_m(x, y));
      }
    }
  }
  const VehicleLimits& v = problem.vehicle;
  double z_lo = o.min_altitude_m.value_or(lo + v.min_clearance_m);
  double z_hi = hi + v.min_clearance_m + geo.v;
  if (v.ceiling.reference == Ceiling::Reference::AboveDatum) z_hi = v.ceiling.value_m;
  if (v.ceiling.reference == Ceiling::Reference::AboveGround) z_hi = ground_hi + v.ceiling.value_m;
  z_hi = o.max_altitude_m.value_or(z_hi);
  z_lo = std::min({z_lo, problem.start.z(), problem.goal.z()});
  z_hi = std::max({z_hi, problem.start.z(), problem.goal.z()});
  const double nz = std::floor((z_hi - z_lo) / geo.v + 1e-9) + 1.0;
  geo.z0 = z_lo;

  const double count = nx * ny * nz;
  if (!(count <= o.max_lattice_nodes)) {
    throw InputError(options_source, "horizontal_cell_m",
                     "the lattice would have " + fmt("%.3g", count) + " nodes, more than " +
                         fmt("%.3g", o.max_lattice_nodes) + "; use larger cells");
  }
  geo.extent = {std::int32_t(nx), std::int32_t(ny), std::int32_t(nz)};
  return geo;
}

/// The nearest node (within radius cells of the nearest cell) with a feasible leg to or
/// from p; nullopt when there is none.
std::optional<LatticeCell> snap(const LatticeGeometry& geo, const TerrainLatticePolicy& policy,
                                const TrajectoryValidator& validator, const Vec3& p, int radius, bool leg_from_p) {
  const LatticeCell c = geo.nearest(p);
  std::optional<LatticeCell> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int dz = -radius; dz <= radius; ++dz) {
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        const LatticeCell n{c.x + dx, c.y + dy, c.z + dz};
        if (!geo.extent.contains(n)) continue;
        const Vec3 q = geo.position(n);
        const double d = (q - p).norm();
        if (d >= best_d || !policy.node_ok(n)) continue;
        const Vec3& a = leg_from_p ? p : q;
        const Vec3& b = leg_from_p ? q : p;
        if (!validator.climb_ok(a, b) || !validator.segment_ok(a, b)) continue;
        best = n;
        best_d = d;
      }
    }
  }
  return best;
}

}  // namespace

PlanResult GridAStar::plan(const PlanningProblem& problem, const PlannerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  const auto finish = [&]() -> PlanResult& {
    // A failure still carries the validator's verdict (too few points), never an empty
    // report that would read as feasible.
    if (result.trajectory.empty()) finish_plan_result(problem, {}, result);
    result.stats.wall_time_s = seconds_since(t0);
    return result;
  };
  if (!check_endpoints(problem, result)) return finish();
  if ((problem.goal - problem.start).norm() > problem.max_range_m) {
    result.status = PlanStatus::NoPath;
    result.reason = "the goal is " + fmt("%.1f m", (problem.goal - problem.start).norm()) +
                    " away, beyond the range limit l_max = " + fmt("%.1f m", problem.max_range_m);
    return finish();
  }

  const LatticeGeometry geo = make_geometry(problem, options_);
  Workspace& ws = *workspace_;
  ws.node_memo.assign(geo.extent.count(), 0);
  const TerrainLatticePolicy policy(geo, problem, ws.node_memo, options_.prune_by_range);

  const std::optional<LatticeCell> s =
      snap(geo, policy, problem.validator, problem.start, options_.snap_radius_cells, true);
  if (!s) {
    result.status = PlanStatus::StartInfeasible;
    result.reason = "no lattice node within " + std::to_string(options_.snap_radius_cells) +
                    " cells can be reached from the start by a feasible leg";
    return finish();
  }
  const std::optional<LatticeCell> g =
      snap(geo, policy, problem.validator, problem.goal, options_.snap_radius_cells, false);
  if (!g) {
    result.status = PlanStatus::GoalInfeasible;
    result.reason = "no lattice node within " + std::to_string(options_.snap_radius_cells) +
                    " cells reaches the goal by a feasible leg";
    return finish();
  }

  SearchLimits limits;
  limits.max_expansions = options.node_budget;
  limits.max_seconds = std::max(0.0, options.time_budget_s - seconds_since(t0));
  limits.stop = options.stop;
  const TerrainProblem search_problem(geo.extent, policy, *g);
  const double first_leg_m = (geo.position(*s) - problem.start).norm();
  const SearchResult<LatticeState> r = ws.search.run(search_problem, LatticeState{*s, first_leg_m}, limits);
  result.stats.nodes_expanded = r.stats.expanded;
  result.stats.nodes_generated = r.stats.generated;
  result.stats.open_peak = r.stats.open_peak;
  result.status = to_plan_status(r.status);

  const std::string lattice = std::to_string(geo.extent.nx) + " x " + std::to_string(geo.extent.ny) + " x " +
                              std::to_string(geo.extent.nz) + " lattice (" + fmt("%.0f m", geo.h) + " x " +
                              fmt("%.0f m", geo.v) + " cells)";
  switch (r.status) {
    case SearchStatus::Found: break;
    case SearchStatus::Exhausted:
      result.reason = "no path on the " + lattice +
                      (options_.prune_by_range ? " within the range limit l_max = " + fmt("%.1f m", problem.max_range_m)
                                               : std::string());
      return finish();
    case SearchStatus::NodeBudget:
      result.reason =
          "node budget of " + std::to_string(options.node_budget) + " expansions exhausted on the " + lattice;
      return finish();
    case SearchStatus::TimeBudget:
      result.reason =
          (options.stop.stop_requested() ? std::string("stopped on request")
                                         : "time budget of " + fmt("%.3g s", options.time_budget_s) + " exhausted") +
          " on the " + lattice;
      return finish();
  }

  std::vector<Vec3> points;
  points.reserve(r.path.size() + 2);
  points.push_back(problem.start);
  for (const LatticeState& st : r.path) points.push_back(geo.position(st.cell));
  points.push_back(problem.goal);
  finish_plan_result(problem, pull_string(problem.validator, merge_collinear(points)), result);
  result.reason = "optimal on the " + lattice +
                  ", string-pulled; turn limit and minimum leg length are not enforced (see the verdict)";
  return finish();
}

}  // namespace uavplan
