#include "uavplan/local/de_local_replanner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "local_replan_support.hpp"
#include "uavplan/map/no_fly_zone.hpp"

namespace uavplan {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The detour encoding: waypoint k (1..K) sits at station t_k = k / (K + 1) of the
/// start-goal chord (in 3D, so the altitude is interpolated too), moved by x[2k-2] along
/// the chord's horizontal left normal and by x[2k-1] vertically.
struct ChordFrame {
  Vec3 start;
  Vec3 goal;
  Vec3 normal;  ///< horizontal, left of the chord
  std::size_t waypoints = 0;

  ChordFrame(const Vec3& s, const Vec3& g, std::size_t k) : start(s), goal(g), waypoints(k) {
    const Vec2 d = (horizontal(g) - horizontal(s)).normalized();
    normal = Vec3(-d.y(), d.x(), 0.0);
  }

  Vec3 waypoint(std::span<const double> x, std::size_t k) const {
    const double t = double(k + 1) / double(waypoints + 1);
    return start + t * (goal - start) + x[2 * k] * normal + x[2 * k + 1] * Vec3::UnitZ();
  }
  /// Writes local_start, the K waypoints and local_goal into out (size K + 2).
  void decode(std::span<const double> x, std::span<Vec3> out) const {
    out[0] = start;
    for (std::size_t k = 0; k < waypoints; ++k) out[k + 1] = waypoint(x, k);
    out[waypoints + 1] = goal;
  }
};

/// The fitness of a candidate during evolution: J of the detour plus weighted penalties
/// for every SPEC §4 violation, by amount so the search has a slope to follow. Cheap exact
/// terms come first (length, legs, turns, climbs, range, ceiling above datum, bounds),
/// then the sampled ones (clearance, no-fly zones, ceiling above ground, exposure) at a
/// coarse step, giving up as soon as the partial sum proves the trial loses (cutoff).
class DetourFitness {
 public:
  DetourFitness(const LocalProblem& p, const ChordFrame& frame, const DeLocalReplannerOptions& o)
      : p_(p), frame_(frame), limits_(p.validator.limits()), map_(p.map),
        radii_(p.validator.radii()), clearance_m_(p.validator.required_clearance_m()),
        allowance_m_(p.validator.band_allowance_m()), points_(frame.waypoints + 4) {
    step_m_ = o.coarse_step_m > 0.0 ? o.coarse_step_m : p.map.resolution_m();
    exposure_step_m_ = o.exposure_step_m > 0.0 ? o.exposure_step_m : 4.0 * step_m_;
    weight_ = o.penalty_weight;
    angle_m_ = o.angle_penalty_m_per_rad;
    margin_m_ = o.coarse_clearance_margin_m;
    const double chord = (p.local_goal - p.local_start).norm();
    offset_ = o.penalty_offset_m > 0.0 ? o.penalty_offset_m : chord;
    points_.front() = p.approach_from;
    points_.back() = p.depart_to;
  }

  double operator()(std::span<const double> x, double cutoff) {
    const std::size_t n = frame_.waypoints + 2;  // detour points, local_start .. local_goal
    std::span<Vec3> detour(points_.data() + 1, n);
    frame_.decode(x, detour);
    const CostWeights& w = p_.cost.weights();

    double length = 0.0;
    double violation = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Vec3& a = detour[i];
      const Vec3& b = detour[i + 1];
      const double leg = (b - a).norm();
      length += leg;
      violation += std::max(0.0, limits_.min_leg_length_m - leg);
      const double climb = TrajectoryValidator::climb_angle_rad(a, b);
      violation += angle_m_ * std::max(0.0, climb - limits_.max_climb_rad);
    }
    // Turns at local_start .. local_goal, the two joins with the reference included, and
    // what the flyable path adds there (SPEC §4.1): the fillet and pitch transition must
    // fit in their share of each leg, and the fillet's middle (the point that cuts the corner
    // most) must clear the floor.
    for (std::size_t i = 1; i <= n; ++i) {
      const Vec3& a = points_[i - 1];
      const Vec3& b = points_[i];
      const Vec3& c = points_[i + 1];
      const double turn = TrajectoryValidator::turn_angle_rad(a, b, c);
      violation += angle_m_ * std::max(0.0, turn - limits_.max_turn_rad);
      const CornerExtent e = corner_extent(a, b, c, radii_);
      // The approach leg has no fillet at its far end (it is where the vehicle is), so the
      // first corner may use all of it; every other leg is shared by two corners.
      const double before = (horizontal(b) - horizontal(a)).norm();
      const double half = std::min(i == 1 ? before : 0.5 * before, 0.5 * (horizontal(c) - horizontal(b)).norm());
      violation += std::max(0.0, std::max(e.tangent_m, e.transition_m) - half);
      violation += fillet_deficit(a, b, c, e);
    }
    violation += std::max(0.0, length - p_.max_length_m);
    // Bounds are a box and an above-datum ceiling a plane: checking waypoints is exact.
    const MapBounds& box = map_.bounds();
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Vec3& q = detour[i];
      violation += std::max({box.x_min_m - q.x(), 0.0, q.x() - box.x_max_m});
      violation += std::max({box.y_min_m - q.y(), 0.0, q.y() - box.y_max_m});
      if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum) {
        violation += std::max(0.0, q.z() - (limits_.ceiling.value_m - allowance_m_));
      }
    }
    double fitness = w.length * length + penalty(violation);
    if (fitness > cutoff) return fitness;

    double exposure = 0.0;
    double sampled = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      sample_leg(detour[i], detour[i + 1], i + 2 == n, exposure, sampled);
      fitness = w.length * length + w.exposure * exposure + penalty(violation + sampled);
      if (fitness > cutoff) return fitness;
    }
    return fitness;
  }

 private:
  double penalty(double violation) const noexcept {
    return violation > 0.0 ? offset_ + weight_ * violation : 0.0;
  }

  /// Samples a leg (its end point only for the last leg, so shared waypoints count once).
  void sample_leg(const Vec3& a, const Vec3& b, bool include_end, double& exposure,
                  double& violation) const {
    const double len = (b - a).norm();
    const auto cells = std::max<std::size_t>(1, std::size_t(std::ceil(len / step_m_)));
    const double ds = len / double(cells);
    const std::size_t samples = include_end ? cells + 1 : cells;
    const bool above_ground = limits_.ceiling.reference == Ceiling::Reference::AboveGround;
    const bool exposure_counts = p_.cost.weights().exposure != 0.0;
    for (std::size_t k = 0; k < samples; ++k) {
      const Vec3 q = a + (double(k) / double(cells)) * (b - a);
      const double gap = q.z() - map_.clearance_floor_m(q.x(), q.y());
      // Integrated deficit in units of one sample step: depth and extent both count.
      violation += std::max(0.0, clearance_m_ + margin_m_ - gap) * ds / step_m_;
      if (map_.no_fly_zone_at(q, allowance_m_) != nullptr) violation += ds;
      if (above_ground) {
        violation += std::max(0.0, q.z() - map_.ground_height_m(q.x(), q.y()) -
                                       (limits_.ceiling.value_m - allowance_m_));
      }
    }
    if (exposure_counts) exposure += leg_exposure(a, b, len);
  }

  /// Clearance deficit at the middle of the fillet at b, where the flown arc is farthest
  /// inside the corner, at the altitude of the pitch transition there.
  double fillet_deficit(const Vec3& a, const Vec3& b, const Vec3& c, const CornerExtent& e) const {
    if (e.tangent_m <= 0.0) return 0.0;
    const Vec2 d_in = (horizontal(b) - horizontal(a)).normalized();
    const Vec2 d_out = (horizontal(c) - horizontal(b)).normalized();
    const Vec2 inside = d_out - d_in;
    if (inside.norm() < 1e-9) return 0.0;
    const double half_turn = 0.5 * std::abs(e.turn_rad);
    const double radius = e.tangent_m / std::tan(half_turn);
    const Vec2 mid = horizontal(b) + radius * (1.0 / std::cos(half_turn) - 1.0) * inside.normalized();
    const double g_in = (b.z() - a.z()) / std::max((horizontal(b) - horizontal(a)).norm(), 1e-9);
    const double g_out = (c.z() - b.z()) / std::max((horizontal(c) - horizontal(b)).norm(), 1e-9);
    const double z = b.z() + 0.25 * e.transition_m * (g_out - g_in);
    return std::max(0.0, clearance_m_ + margin_m_ - (z - map_.clearance_floor_m(mid.x(), mid.y())));
  }

  /// Midpoint rule at the exposure step, as the cost model integrates (at its own step).
  double leg_exposure(const Vec3& a, const Vec3& b, double len) const {
    const auto cells = std::max<std::size_t>(1, std::size_t(std::ceil(len / exposure_step_m_)));
    double sum = 0.0;
    for (std::size_t k = 0; k < cells; ++k) {
      sum += map_.threat_probability(a + ((double(k) + 0.5) / double(cells)) * (b - a));
    }
    return sum * len / double(cells);
  }

  const LocalProblem& p_;
  const ChordFrame& frame_;
  const VehicleLimits& limits_;
  const MapQuery& map_;
  TurnRadii radii_;
  double clearance_m_;
  double allowance_m_;
  std::vector<Vec3> points_;  ///< approach_from, detour, depart_to
  double step_m_ = 100.0;
  double exposure_step_m_ = 400.0;
  double weight_ = 10.0;
  double angle_m_ = 1000.0;
  double margin_m_ = 5.0;
  double offset_ = 0.0;
};

/// Number of intermediate waypoints for this chord: at most K, and few enough that the
/// fixed along-chord spacing keeps every leg at least l_min long.
std::size_t effective_waypoints(const LocalProblem& p, std::size_t k) {
  const double chord = (horizontal(p.local_goal) - horizontal(p.local_start)).norm();
  const double lmin = p.validator.limits().min_leg_length_m;
  if (lmin <= 0.0) return std::max<std::size_t>(k, 1);
  const double fit = std::floor(chord / lmin) - 1.0;
  return std::clamp<std::size_t>(fit >= 1.0 ? std::size_t(fit) : 1, 1, std::max<std::size_t>(k, 1));
}

struct Box {
  double lateral = 0.0;
  double up = 0.0;
  double down = 0.0;
};

Box offset_box(const LocalProblem& p, const DeLocalReplannerOptions& o) {
  Box b;
  const double chord = (horizontal(p.local_goal) - horizontal(p.local_start)).norm();
  b.lateral = (o.lateral_bound_m > 0.0 ? o.lateral_bound_m : std::clamp(0.6 * chord, 1000.0, 6000.0)) *
              std::max(1.0, p.window_scale);
  const Ceiling& c = p.validator.limits().ceiling;
  if (o.climb_bound_m > 0.0) {
    b.up = o.climb_bound_m;
  } else if (c.reference == Ceiling::Reference::AboveDatum) {
    b.up = std::max(0.0, c.value_m - std::min(p.local_start.z(), p.local_goal.z()));
  } else {
    b.up = 1500.0;
  }
  b.down = std::max(0.0, o.descent_bound_m);
  return b;
}

/// The stretch [t0, t1] of the chord (as fractions of it) where the straight chord
/// breaks a point constraint, or [0.3, 0.7] when it breaks none.
std::pair<double, double> blocked_stretch(const LocalProblem& p) {
  const double len = (p.local_goal - p.local_start).norm();
  const auto n = std::max<std::size_t>(2, std::size_t(std::ceil(len / p.map.resolution_m())));
  double t0 = 2.0, t1 = -1.0;
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = double(k) / double(n);
    if (!p.validator.point_ok(p.local_start + t * (p.local_goal - p.local_start))) {
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
    }
  }
  return t1 >= t0 ? std::pair{t0, t1} : std::pair{0.3, 0.7};
}

/// 1 on [t0, t1], easing to 0 over `ramp` on both sides (smoothstep).
double plateau(double t, double t0, double t1, double ramp) {
  const auto ease = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
  };
  if (t < t0) return ease(1.0 - (t0 - t) / ramp);
  if (t > t1) return ease(1.0 - (t - t1) / ramp);
  return 1.0;
}

/// Starting members: the chord itself; detours left, right and over the blocked stretch
/// of the chord at several sizes; whole-chord bumps; random smooth shapes (three sine
/// modes per axis). DE then refines. Uniform random members (Algorithm 1) would be
/// zig-zags that break the turn limit almost everywhere.
std::vector<std::vector<double>> initial_members(std::size_t members, std::size_t k,
                                                 const Box& box,
                                                 std::pair<double, double> blocked,
                                                 std::uint64_t seed) {
  std::vector<std::vector<double>> out;
  auto shape = [&](auto lateral, auto vertical) {
    std::vector<double> x(2 * k);
    for (std::size_t i = 0; i < k; ++i) {
      const double t = double(i + 1) / double(k + 1);
      x[2 * i] = lateral(t);
      x[2 * i + 1] = vertical(t);
    }
    out.push_back(std::move(x));
  };
  const auto zero = [](double) { return 0.0; };
  const double pi = std::numbers::pi;
  // Not a structured binding: clang before 16 cannot capture one in a lambda (fuzz preset).
  const double t0 = blocked.first, t1 = blocked.second;
  shape(zero, zero);
  for (double a : {1.0 / 3.0, 2.0 / 3.0, 1.0}) {
    const auto local = [&, a](double sign, double size) {
      return [=](double t) { return sign * a * size * plateau(t, t0, t1, 0.25); };
    };
    shape(local(1.0, box.lateral), zero);
    shape(local(-1.0, box.lateral), zero);
    shape(zero, local(1.0, box.up));
  }
  for (double a : {0.25, 0.5, 0.75, 1.0}) {
    shape([&](double t) { return a * box.lateral * std::sin(pi * t); }, zero);
    shape([&](double t) { return -a * box.lateral * std::sin(pi * t); }, zero);
    shape(zero, [&](double t) { return a * box.up * std::sin(pi * t); });
  }
  DeRandom rng(seed ^ 0x9e3779b97f4a7c15ULL);
  while (out.size() < members) {
    double lat[3], ver[3];
    for (int m = 0; m < 3; ++m) {
      const double scale = m == 0 ? 1.0 : 0.3;
      lat[m] = scale * rng.uniform(-box.lateral, box.lateral);
      ver[m] = scale * rng.uniform(-box.down, box.up);
    }
    auto modes = [pi](const double* a) {
      return [a, pi](double t) {
        return a[0] * std::sin(pi * t) + a[1] * std::sin(2 * pi * t) + a[2] * std::sin(3 * pi * t);
      };
    };
    shape(modes(lat), modes(ver));
  }
  out.resize(members);
  return out;
}

/// Coordinate pattern search from x (in place) on the same fitness: each coordinate is
/// stepped up and down, steps halve after a sweep that finds nothing. DE is good at
/// finding the basin and slow at its floor; this takes the last metres off cheaply.
double polish(DetourFitness& fitness, std::vector<double>& x, double cost,
              std::span<const double> lower, std::span<const double> upper,
              std::size_t max_evaluations, Clock::time_point deadline,
              std::size_t& evaluations) {
  std::vector<double> step(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) step[j] = 0.02 * (upper[j] - lower[j]);
  std::size_t used = 0;
  while (used < max_evaluations && Clock::now() < deadline) {
    bool improved = false;
    for (std::size_t j = 0; j < x.size() && used < max_evaluations; ++j) {
      if (step[j] < 1.0) continue;
      for (double sign : {1.0, -1.0}) {
        const double keep = x[j];
        x[j] = std::clamp(keep + sign * step[j], lower[j], upper[j]);
        const double c = fitness(x, cost);
        ++used;
        if (c < cost) {
          cost = c;
          improved = true;
          break;
        }
        x[j] = keep;
      }
    }
    if (!improved) {
      bool any = false;
      for (double& s : step) {
        s *= 0.5;
        any |= s >= 1.0;
      }
      if (!any) break;
    }
  }
  evaluations += used;
  return cost;
}

/// The full validator has the last word: it judges the polished winner, then the fittest
/// members in order; the first it accepts is the answer. Without one, the winner is
/// returned with its verdict. Returns whether the detour in `out` is feasible.
bool pick_detour(const LocalProblem& problem, const ChordFrame& frame, const DeResult& run,
                 std::size_t finalists, LocalResult& out) {
  std::vector<std::size_t> order(run.costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&run](std::size_t a, std::size_t b) { return run.costs[a] < run.costs[b]; });
  const std::size_t dim = run.best.size();
  std::vector<Vec3> detour(frame.waypoints + 2);
  finalists = std::clamp<std::size_t>(finalists, 1, order.size());
  for (std::size_t f = 0; f <= finalists; ++f) {
    const std::span<const double> x =
        f == 0 ? std::span<const double>(run.best)
               : std::span<const double>(run.population.data() + order[f - 1] * dim, dim);
    frame.decode(x, detour);
    ValidationReport verdict = local_detail::judge_detour(problem, detour);
    const bool feasible = verdict.feasible();
    if (feasible || f == 0) {
      out.detour = detour;
      out.verdict = std::move(verdict);
    }
    if (feasible) return true;
  }
  return false;
}

}  // namespace

DeLocalReplanner::DeLocalReplanner(DeLocalReplannerOptions options) : options_(options) {
  if (options_.waypoints == 0) {
    throw std::invalid_argument("DE local replanner: waypoints must be at least 1");
  }
  if (!(options_.evolution_budget_fraction > 0.0 &&
        options_.evolution_budget_fraction <= options_.polish_budget_fraction &&
        options_.polish_budget_fraction <= 1.0)) {
    throw std::invalid_argument(
        "DE local replanner: budget fractions must satisfy 0 < evolution <= polish <= 1");
  }
}

LocalResult DeLocalReplanner::replan(const LocalProblem& problem) {
  const auto t0 = Clock::now();
  LocalResult result;
  if (auto why = local_detail::invalid_problem_reason(problem)) {
    result.status = LocalStatus::InvalidProblem;
    result.reason = *why;
    result.verdict = problem.validator.validate(std::span<const Vec3>{}, std::nullopt);  // too few points: not feasible
    result.wall_time_s = seconds_since(t0);
    return result;
  }
  const std::size_t k = effective_waypoints(problem, options_.waypoints);
  const ChordFrame frame(problem.local_start, problem.local_goal, k);
  const Box box = offset_box(problem, options_);
  std::vector<double> lower(2 * k), upper(2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    lower[2 * i] = -box.lateral;
    upper[2 * i] = box.lateral;
    lower[2 * i + 1] = -box.down;
    upper[2 * i + 1] = box.up;
  }
  DeOptions de = options_.de;
  de.seed = problem.seed;
  de.time_budget_s = problem.time_budget_s * options_.evolution_budget_fraction;
  DifferentialEvolution optimiser(lower, upper, de);
  DetourFitness fitness(problem, frame, options_);
  const auto seeds =
      initial_members(de.population, k, box, blocked_stretch(problem), problem.seed);
  const DifferentialEvolution::BoundedObjective objective =
      [&fitness](std::span<const double> x, double cutoff) { return fitness(x, cutoff); };
  DeResult run = optimiser.minimise(objective, seeds);
  if (options_.polish_evaluations > 0) {
    const auto deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                 problem.time_budget_s * options_.polish_budget_fraction));
    run.best_cost = polish(fitness, run.best, run.best_cost, lower, upper,
                           options_.polish_evaluations, deadline, run.evaluations);
  }

  const bool feasible = pick_detour(problem, frame, run, options_.finalists, result);
  result.cost = problem.cost.evaluate(result.detour);
  result.iterations = run.generations;
  result.evaluations = run.evaluations;
  result.stop_reason = std::string(to_string(run.stop_reason));
  if (feasible) {
    result.status = LocalStatus::Success;
    result.reason = "feasible detour";
  } else {
    const bool endpoint_bad = !problem.validator.point_ok(problem.local_start) ||
                              !problem.validator.point_ok(problem.local_goal);
    result.status = run.stop_reason == DeStopReason::TimeBudget && !endpoint_bad
                        ? LocalStatus::Budget
                        : LocalStatus::Infeasible;
    result.reason = "no feasible detour found (" + result.stop_reason + "); best candidate: " +
                    local_detail::describe_violations(problem, result.verdict, result.detour.size());
  }
  result.wall_time_s = seconds_since(t0);
  return result;
}

}  // namespace uavplan
