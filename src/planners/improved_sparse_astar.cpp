#include "uavplan/planners/improved_sparse_astar.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "uavplan/core/deadline.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/planners/planner_support.hpp"

namespace uavplan {

namespace {

// Same slack as the validator's length check, so a leg exactly l_min long is accepted.
constexpr double length_slack_m = 1e-6;
// A removal must lower J by more than rounding noise, or the loop could cycle on ties.
constexpr double min_gain = 1e-9;

/// Whether dropping points[i] keeps every constraint of SPEC §4 that the new leg
/// points[i-1] -> points[i+1] touches: clearance/no-fly/ceiling/bounds (segment_ok), climb,
/// the turns at both neighbours (and at the ends against approach_from / depart_to), l_min
/// unless it becomes the last leg, and the range. Returns the drop in J, or nullopt.
std::optional<double> removal_gain(const PlanningProblem& pb, const std::vector<Vec3>& q, std::size_t i,
                                   double total_length_m, bool require_gain) {
  const std::size_t n = q.size();
  if (i == 0 || i + 1 >= n) return std::nullopt;
  const Vec3& a = q[i - 1];
  const Vec3& b = q[i];
  const Vec3& c = q[i + 1];
  const TrajectoryValidator& v = pb.validator;
  const double ac = (c - a).norm();
  const bool becomes_last = i + 2 == n;
  if (!becomes_last && ac + length_slack_m < pb.vehicle.min_leg_length_m) return std::nullopt;
  const double new_length = total_length_m - (b - a).norm() - (c - b).norm() + ac;
  if (new_length > pb.max_range_m + length_slack_m) return std::nullopt;
  const double gain = pb.cost.segment_cost(a, b) + pb.cost.segment_cost(b, c) - pb.cost.segment_cost(a, c);
  if (require_gain && !(gain > min_gain)) return std::nullopt;
  if (!v.climb_ok(a, c)) return std::nullopt;
  // The corners at both ends of the new leg (and the neighbours' fit, which the
  // half-leg rule of corner_ok covers).
  if (i >= 2) {
    if (!v.corner_ok(q[i - 2], a, c)) return std::nullopt;
  } else if (pb.approach_from && !v.corner_ok(*pb.approach_from, a, c)) {
    return std::nullopt;
  }
  if (i + 2 < n) {
    if (!v.corner_ok(a, c, q[i + 2])) return std::nullopt;
  } else if (pb.depart_to && !v.corner_ok(a, c, *pb.depart_to)) {
    return std::nullopt;
  }
  if (!v.segment_ok(a, c)) return std::nullopt;
  return gain;
}

/// Stage (a) with a safety net: a merged run is re-checked with segment_ok (its samples
/// fall elsewhere than the original legs'), and kept whole when the check fails.
std::vector<Vec3> keep_feature_points(const PlanningProblem& pb, const std::vector<Vec3>& path, double tolerance_m) {
  const auto idx = ImprovedSparseAStar::feature_point_indices(path, tolerance_m);
  std::vector<Vec3> out;
  out.reserve(idx.size());
  out.push_back(path[idx.front()]);
  for (std::size_t k = 1; k < idx.size(); ++k) {
    const std::size_t i0 = idx[k - 1];
    const std::size_t i1 = idx[k];
    if (i1 > i0 + 1 && !pb.validator.segment_ok(path[i0], path[i1])) {
      for (std::size_t m = i0 + 1; m < i1; ++m) out.push_back(path[m]);
    }
    out.push_back(path[i1]);
  }
  return out;
}

/// Moves the inner points of one subdivided leg a -> b towards the target clearance, left
/// to right. Each point tries the full move, then smaller ones; the chord height stays
/// feasible as a fallback because the leg to the next chord point was checked already.
void follow_terrain_on_leg(const PlanningProblem& pb, std::vector<Vec3>& pts, std::size_t first, std::size_t last,
                           const Vec3& b, double clearance_m) {
  const TrajectoryValidator& v = pb.validator;
  for (std::size_t m = first; m < last; ++m) {
    const Vec3& prev = pts[m - 1];
    const Vec3& next = m + 1 < last ? pts[m + 1] : b;
    const Vec3 chord = pts[m];
    const double target = pb.map.obstacle_height_m(chord.x(), chord.y()) + clearance_m;
    for (const double s : {1.0, 0.5, 0.25}) {
      const Vec3 cand(chord.x(), chord.y(), chord.z() + s * (target - chord.z()));
      if (!(v.climb_ok(prev, cand) && v.climb_ok(cand, next) && v.segment_ok(prev, cand) && v.segment_ok(cand, next))) {
        continue;
      }
      // The pitch transitions at the previous point, this one and the next change too.
      const Vec3 keep = pts[m];
      pts[m] = cand;
      const std::vector<Vec3> window = {m >= 2 ? pts[m - 2] : prev, prev, cand, next, m + 2 < last ? pts[m + 2] : b};
      const bool corners = (m < 2 || v.corner_ok(window[0], prev, cand)) && v.corner_ok(prev, cand, next) &&
                           v.corner_ok(cand, next, window[4]);
      if (corners) break;
      pts[m] = keep;
    }
  }
}

std::vector<Vec3> subdivide(const PlanningProblem& pb, const std::vector<Vec3>& q, bool follow, double clearance_m,
                            double max_cost_increase) {
  const double lmin = pb.vehicle.min_leg_length_m;
  if (q.size() < 2) return q;
  std::vector<Vec3> out;
  out.reserve(q.size() * 4);
  out.push_back(q.front());
  for (std::size_t i = 1; i < q.size(); ++i) {
    const Vec3& a = q[i - 1];
    const Vec3& b = q[i];
    // Pieces are measured horizontally, so a later height change cannot make one shorter
    // than l_min, and every inner point turns by zero (the horizontal line is kept).
    const double horizontal_m = (horizontal(b) - horizontal(a)).norm();
    const auto pieces = lmin > 0.0 ? static_cast<std::size_t>(std::floor(horizontal_m / lmin)) : 1;
    const std::size_t first = out.size();
    for (std::size_t m = 1; m < pieces; ++m) out.push_back(a + (double(m) / double(pieces)) * (b - a));
    if (follow && pieces >= 2) {
      const std::vector<Vec3> chord(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
      follow_terrain_on_leg(pb, out, first, out.size(), b, clearance_m);
      double followed = pb.cost.segment_cost(out[first - 1], out[first]);
      for (std::size_t m = first + 1; m < out.size(); ++m) followed += pb.cost.segment_cost(out[m - 1], out[m]);
      followed += pb.cost.segment_cost(out.back(), b);
      const double straight = pb.cost.segment_cost(a, b);
      if (followed > straight * (1.0 + max_cost_increase)) {
        std::copy(chord.begin(), chord.end(), out.begin() + static_cast<std::ptrdiff_t>(first));
      }
    }
    out.push_back(b);
  }
  return out;
}

/// A path between the stages, with the validator's count of its violations.
struct StagedPath {
  std::vector<Vec3> points;
  std::size_t violations;
};

/// Every stage checks the constraints it touches, but the validator has the last word on
/// the whole flyable path: a stage's output replaces the current path only when it is
/// not worse, so a feasible path is never traded for an infeasible one.
void adopt(const PlanningProblem& pb, StagedPath& path, std::vector<Vec3> next) {
  const std::size_t v = pb.validator.validate(next, pb.max_range_m).violations.size();
  if (v <= path.violations) {
    path.points = std::move(next);
    path.violations = v;
  }
}

/// Stages (a), (b) and (b+) as `o` switches them on.
void improve_before_secondary(const ImprovedSparseAStarOptions& o, const PlanningProblem& pb, StagedPath& path) {
  if (o.extract_feature_points) adopt(pb, path, keep_feature_points(pb, path.points, o.feature_tolerance_m));
  if (o.reject_redundant_points) {
    std::vector<Vec3> next = path.points;
    ImprovedSparseAStar::reject_redundant_points(pb, next);
    adopt(pb, path, std::move(next));
  }
  if (o.shortcut || o.relax_waypoints) {
    std::vector<Vec3> next = path.points;
    if (o.shortcut) shortcut_path(pb, next);
    if (o.relax_waypoints) relax_waypoints(pb, next, o.relaxation);
    // The stage lowers the polyline's J; what is reported is the flyable path's.
    const double before = pb.cost.evaluate(pb.validator.path_of(path.points)).total;
    const double after = pb.cost.evaluate(pb.validator.path_of(next)).total;
    if (after < before) adopt(pb, path, std::move(next));
  }
}

/// Stage (c), when `o` switches it on.
void secondary_stage(const ImprovedSparseAStarOptions& o, const PlanningProblem& pb, StagedPath& path) {
  if (!o.secondary_optimisation) return;
  std::vector<Vec3> next = path.points;
  ImprovedSparseAStar::secondary_optimisation(pb, next, o.follow_terrain, o.terrain_clearance_m,
                                              o.terrain_follow_max_cost_increase);
  adopt(pb, path, std::move(next));
}

}  // namespace

ImprovedSparseAStar::ImprovedSparseAStar(ImprovedSparseAStarOptions options)
    : options_(options), sparse_(options.search) {
  if (!(options_.feature_tolerance_m >= 0.0) || !(options_.terrain_clearance_m >= 0.0) ||
      !(options_.terrain_follow_max_cost_increase >= 0.0) || !(options_.loose_range_factor >= 0.0) ||
      !std::isfinite(options_.loose_range_factor)) {
    throw std::invalid_argument("improved sparse A*: tolerances and loose_range_factor must be non-negative");
  }
  const PathRelaxationOptions& r = options_.relaxation;
  if (!(r.initial_step_fraction > 0.0) || !(r.min_step_fraction > 0.0) || r.max_passes < 0) {
    throw std::invalid_argument("improved sparse A*: relaxation steps must be positive, passes >= 0");
  }
}

std::vector<PlannerParameter> ImprovedSparseAStar::parameters() const {
  auto params = sparse_.parameters();
  params.push_back({"extract_feature_points", options_.extract_feature_points ? 1.0 : 0.0});
  params.push_back({"feature_tolerance_m", options_.feature_tolerance_m});
  params.push_back({"reject_redundant_points", options_.reject_redundant_points ? 1.0 : 0.0});
  params.push_back({"shortcut", options_.shortcut ? 1.0 : 0.0});
  params.push_back({"relax_waypoints", options_.relax_waypoints ? 1.0 : 0.0});
  params.push_back({"relaxation_initial_step_fraction", options_.relaxation.initial_step_fraction});
  params.push_back({"relaxation_min_step_fraction", options_.relaxation.min_step_fraction});
  params.push_back({"relaxation_max_passes", double(options_.relaxation.max_passes)});
  params.push_back({"relaxation_refinements", double(options_.relaxation.refinements)});
  params.push_back({"secondary_optimisation", options_.secondary_optimisation ? 1.0 : 0.0});
  params.push_back({"follow_terrain", options_.follow_terrain ? 1.0 : 0.0});
  params.push_back({"terrain_clearance_m", options_.terrain_clearance_m});
  params.push_back({"terrain_follow_max_cost_increase", options_.terrain_follow_max_cost_increase});
  params.push_back({"loose_range_factor", options_.loose_range_factor});
  return params;
}

std::vector<std::size_t> ImprovedSparseAStar::feature_point_indices(std::span<const Vec3> path, double tolerance_m) {
  std::vector<std::size_t> idx;
  if (path.empty()) return idx;
  idx.push_back(0);
  for (std::size_t n = 1; n + 1 < path.size(); ++n) {
    const Vec3 before = path[n] - path[n - 1];
    const Vec3 after = path[n + 1] - path[n];
    // Eq. 15 on x and y; z is added so that the start or end of a climb survives too
    // (dropping it would change the altitude profile, not just the waypoint count).
    const double second =
        std::abs(after.x() - before.x()) + std::abs(after.y() - before.y()) + std::abs(after.z() - before.z());
    if (second >= tolerance_m) idx.push_back(n);
  }
  if (path.size() > 1) idx.push_back(path.size() - 1);
  return idx;
}

void ImprovedSparseAStar::reject_redundant_points(const PlanningProblem& pb, std::vector<Vec3>& q) {
  // Greedy: always drop the point whose removal lowers J most. Only the candidates next to
  // a removal change, so their gains are re-evaluated and the rest are kept.
  constexpr double none = -std::numeric_limits<double>::infinity();
  double total = polyline_length_m(q);
  std::vector<double> gain(q.size(), none);
  auto evaluate = [&](std::size_t i) {
    const auto g = removal_gain(pb, q, i, total, true);
    gain[i] = g ? *g : none;
  };
  for (std::size_t i = 1; i + 1 < q.size(); ++i) evaluate(i);
  while (q.size() > 2) {
    std::size_t best = 0;
    for (std::size_t i = 1; i + 1 < q.size(); ++i) {
      if (gain[i] > none && (best == 0 || gain[i] > gain[best])) best = i;
    }
    if (best == 0) break;
    total += (q[best + 1] - q[best - 1]).norm() - (q[best] - q[best - 1]).norm() - (q[best + 1] - q[best]).norm();
    q.erase(q.begin() + static_cast<std::ptrdiff_t>(best));
    gain.erase(gain.begin() + static_cast<std::ptrdiff_t>(best));
    // Candidate j looks at points j-2 .. j+2, so j in [best-2, best+1] saw the change.
    const std::size_t lo = best >= 3 ? best - 2 : 1;
    const std::size_t hi = std::min(best + 2, q.size() - 1);
    for (std::size_t j = lo; j < hi; ++j) evaluate(j);
  }
}

void ImprovedSparseAStar::secondary_optimisation(const PlanningProblem& pb, std::vector<Vec3>& q, bool follow_terrain,
                                                 double terrain_clearance_m, double max_cost_increase) {
  // l_min first: a leg (not the last) shorter than l_min loses one of its ends when the
  // result stays feasible, even if J rises a little: eq. 3 is a hard constraint.
  const double lmin = pb.vehicle.min_leg_length_m;
  for (bool changed = true; changed && q.size() > 2;) {
    changed = false;
    const double total = polyline_length_m(q);
    for (std::size_t i = 0; i + 2 < q.size(); ++i) {
      if ((q[i + 1] - q[i]).norm() + length_slack_m >= lmin) continue;
      for (const std::size_t drop : {i + 1, i}) {
        if (removal_gain(pb, q, drop, total, false)) {
          q.erase(q.begin() + static_cast<std::ptrdiff_t>(drop));
          changed = true;
          break;
        }
      }
      if (changed) break;
    }
  }
  std::vector<Vec3> out = subdivide(pb, q, follow_terrain, terrain_clearance_m, max_cost_increase);
  // Terrain following lengthens the path a little; never past l_max.
  if (follow_terrain && polyline_length_m(out) > pb.max_range_m) out = subdivide(pb, q, false, 0.0, 0.0);
  q = std::move(out);
}

PlanResult ImprovedSparseAStar::plan(const PlanningProblem& problem, const PlannerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result = sparse_.plan(problem, options);
  if (!result.found()) return result;
  StagedPath path{result.trajectory.points, result.verdict.violations.size()};
  improve_before_secondary(options_, problem, path);
  secondary_stage(options_, problem, path);
  finish_plan_result(problem, std::move(path.points), result);
  if (options_.loose_range_factor > 1.0 && result.stats.nodes_range_pruned > 0) {
    replan_with_loose_range(problem, options, seconds_since(t0), result);
  }
  result.stats.wall_time_s = seconds_since(t0);
  return result;
}

void ImprovedSparseAStar::replan_with_loose_range(const PlanningProblem& problem, const PlannerOptions& options,
                                                  double seconds_used, PlanResult& first) {
  PlannerOptions rest = options;
  rest.time_budget_s -= seconds_used;
  rest.node_budget -= std::min(rest.node_budget, first.stats.nodes_expanded);
  // The first plan found a path: a loosened lattice that finds none proves nothing.
  rest.last_resorts = false;
  if (!(rest.time_budget_s > 0.0) || rest.node_budget == 0 || options.stop.stop_requested()) return;
  PlanningProblem loose = problem;
  loose.max_range_m = options_.loose_range_factor * problem.max_range_m;
  PlanResult second = sparse_.plan(loose, rest);
  first.stats.nodes_expanded += second.stats.nodes_expanded;
  first.stats.nodes_generated += second.stats.nodes_generated;
  first.stats.nodes_refused += second.stats.nodes_refused;
  first.stats.open_peak = std::max(first.stats.open_peak, second.stats.open_peak);
  if (!second.found() || options.stop.stop_requested()) return;
  StagedPath path{second.trajectory.points, second.verdict.violations.size()};
  improve_before_secondary(options_, loose, path);
  // From here on the true range: the relaxed path must fit it, and stage (c) keeps it so.
  if (!problem.validator.validate(path.points, problem.max_range_m).feasible()) return;
  path.violations = 0;
  secondary_stage(options_, problem, path);
  // The one validator, against the true range, has the last word (finish_plan_result).
  finish_plan_result(problem, std::move(path.points), second);
  if (!second.feasible() || (first.feasible() && !(second.cost.total < first.cost.total))) return;
  second.stats = first.stats;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "planned again with l_max loosened to %.4g x (%zu children of the first plan dropped by the range): "
                "cheaper, certified against the true l_max",
                options_.loose_range_factor, first.stats.nodes_range_pruned);
  second.reason = buf;
  first = std::move(second);
}

}  // namespace uavplan
