#include "uavplan/local/detour_objective.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "local_replan_support.hpp"
#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/local/threat_probability_grid.hpp"

namespace uavplan {

namespace {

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

/// How far a waypoint at altitude z may climb: the option, else up to an above-datum
/// ceiling, else 1500 m.
double climb_room(const LocalProblem& p, const DeLocalReplannerOptions& o, double z) {
  const Ceiling& c = p.validator.limits().ceiling;
  if (o.climb_bound_m > 0.0) return o.climb_bound_m;
  if (c.reference == Ceiling::Reference::AboveDatum) return std::max(0.0, c.value_m - z);
  return 1500.0;
}

Box offset_box(const LocalProblem& p, const DeLocalReplannerOptions& o) {
  Box b;
  const double chord = (horizontal(p.local_goal) - horizontal(p.local_start)).norm();
  b.lateral = (o.lateral_bound_m > 0.0 ? o.lateral_bound_m : std::clamp(0.6 * chord, 1000.0, 6000.0)) *
              std::max(1.0, p.window_scale);
  b.up = climb_room(p, o, std::min(p.local_start.z(), p.local_goal.z()));
  b.down = std::max(0.0, o.descent_bound_m);
  return b;
}

/// a[0] sin(pi t) + a[1] sin(2 pi t) + a[2] sin(3 pi t): a smooth shape along the detour
/// that vanishes at both ends.
double three_modes(const double* a, double t) {
  const double pi = std::numbers::pi;
  return a[0] * std::sin(pi * t) + a[1] * std::sin(2 * pi * t) + a[2] * std::sin(3 * pi * t);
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
std::vector<std::vector<double>> initial_members(std::size_t members, std::size_t k, const Box& box,
                                                 std::pair<double, double> blocked, std::uint64_t seed) {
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
    shape([&lat](double t) { return three_modes(lat, t); }, [&ver](double t) { return three_modes(ver, t); });
  }
  out.resize(members);
  return out;
}

/// The points of a detour where it turns or changes grade (its waypoints less those on
/// the straight line between their neighbours, to a millimetre): the lattice's detours
/// continue straight through many of theirs.
std::vector<Vec3> turning_points(std::span<const Vec3> detour) {
  std::vector<Vec3> kept;
  for (std::size_t i = 1; i + 1 < detour.size(); ++i) {
    const Vec3& a = kept.empty() ? detour.front() : kept.back();
    const Vec3& c = detour[i + 1];
    const Vec3 ac = c - a;
    const double t = ac.squaredNorm() > 0.0 ? std::clamp((detour[i] - a).dot(ac) / ac.squaredNorm(), 0.0, 1.0) : 0.0;
    if ((detour[i] - (a + t * ac)).norm() > 1e-3) kept.push_back(detour[i]);
  }
  return kept;
}

/// Horizontal unit normals of the bisectors at each point of `inner` (between its
/// neighbours, start and goal at the ends): a waypoint moved along it keeps its legs'
/// directions balanced.
std::vector<Vec3> bisector_normals(const Vec3& start, std::span<const Vec3> inner, const Vec3& goal) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < inner.size(); ++k) {
    const Vec3& a = k == 0 ? start : inner[k - 1];
    const Vec3& c = k + 1 == inner.size() ? goal : inner[k + 1];
    const Vec2 in = horizontal(inner[k]) - horizontal(a), out_dir = horizontal(c) - horizontal(inner[k]);
    Vec2 d = (in.norm() > 0.0 ? Vec2(in.normalized()) : Vec2::Zero()) +
             (out_dir.norm() > 0.0 ? Vec2(out_dir.normalized()) : Vec2::Zero());
    if (d.norm() < 1e-9) d = in.norm() > 0.0 ? Vec2(in) : Vec2(1.0, 0.0);
    d.normalize();
    out.emplace_back(-d.y(), d.x(), 0.0);
  }
  return out;
}

/// How far a point may move along the horizontal unit direction d, back (lo <= 0) and
/// forth (hi >= 0), and stay inside the box: the validator's flyable bounds, so no offset
/// the encoding can reach is refused for the map's edge alone. A point outside the box
/// (no interval through 0) leaves the bounds as they were.
void clip_to_box(const MapBounds& box, const Vec3& p, const Vec3& d, double& lo, double& hi) {
  double a = -std::numeric_limits<double>::infinity(), b = std::numeric_limits<double>::infinity();
  const auto slab = [&](double x, double dx, double x0, double x1) {
    if (dx == 0.0) {
      if (x < x0 || x > x1) a = 1.0, b = -1.0;
      return;
    }
    const double s0 = (x0 - x) / dx, s1 = (x1 - x) / dx;
    a = std::max(a, std::min(s0, s1));
    b = std::min(b, std::max(s0, s1));
  };
  slab(p.x(), d.x(), box.x_min_m, box.x_max_m);
  slab(p.y(), d.y(), box.y_min_m, box.y_max_m);
  if (!(a <= 0.0 && b >= 0.0)) return;
  lo = std::max(lo, a);
  hi = std::min(hi, b);
}

/// Random smooth shapes round a lattice frame: x = 0 (the lattice detour) first, then
/// three sine modes per axis at sizes from a tenth of the box to all of it.
std::vector<std::vector<double>> lattice_members(std::size_t members, std::span<const double> lower,
                                                 std::span<const double> upper, std::uint64_t seed) {
  const std::size_t k = lower.size() / 2;
  std::vector<std::vector<double>> out{std::vector<double>(2 * k, 0.0)};
  DeRandom rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t m = 1; m < members; ++m) {
    const double size = std::array<double, 4>{0.1, 0.25, 0.5, 1.0}[m % 4];
    double lat[3], ver[3];
    for (int j = 0; j < 3; ++j) {
      lat[j] = rng.uniform(-1.0, 1.0) * (j == 0 ? 1.0 : 0.3);
      ver[j] = rng.uniform(-1.0, 1.0) * (j == 0 ? 1.0 : 0.3);
    }
    std::vector<double> x(2 * k);
    for (std::size_t i = 0; i < k; ++i) {
      const double t = double(i + 1) / double(k + 1);
      const double wl = three_modes(lat, t), wv = three_modes(ver, t);
      x[2 * i] = std::clamp(size * (wl >= 0.0 ? wl * upper[2 * i] : -wl * lower[2 * i]), lower[2 * i], upper[2 * i]);
      x[2 * i + 1] = std::clamp(size * (wv >= 0.0 ? wv * upper[2 * i + 1] : -wv * lower[2 * i + 1]), lower[2 * i + 1],
                                upper[2 * i + 1]);
    }
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace

DetourSearchSpace::DetourSearchSpace(const LocalProblem& problem, const DeLocalReplannerOptions& options,
                                     std::span<const Vec3> lattice_detour)
    : problem_(problem),
      encoding_(problem.local_start, problem.local_goal, turning_points(lattice_detour), std::vector<Vec3>{}) {
  encoding_.normals = bisector_normals(problem.local_start, encoding_.base_points, problem.local_goal);
  // The box is per waypoint (lattice_members reads it): lateral_, up_ and down_ serve the
  // chord frame's structured members only.
  const std::size_t k = encoding_.waypoints;
  lower_.resize(2 * k);
  upper_.resize(2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3& a = i == 0 ? problem.local_start : encoding_.base_points[i - 1];
    const Vec3& b = encoding_.base_points[i];
    const Vec3& d = i + 1 == k ? problem.local_goal : encoding_.base_points[i + 1];
    const double reach = 0.5 * std::min((horizontal(b) - horizontal(a)).norm(), (horizontal(d) - horizontal(b)).norm());
    lower_[2 * i] = -reach;
    upper_[2 * i] = reach;
    clip_to_box(problem.validator.flyable_bounds(), b, encoding_.normals[i], lower_[2 * i], upper_[2 * i]);
    lower_[2 * i + 1] = -std::max(0.0, options.descent_bound_m);
    upper_[2 * i + 1] = climb_room(problem, options, b.z());
  }
}

DetourSearchSpace::DetourSearchSpace(const LocalProblem& problem, const DeLocalReplannerOptions& options)
    : problem_(problem),
      encoding_(problem.local_start, problem.local_goal, effective_waypoints(problem, options.waypoints)) {
  const Box box = offset_box(problem, options);
  lateral_ = box.lateral;
  up_ = box.up;
  down_ = box.down;
  const std::size_t k = encoding_.waypoints;
  lower_.resize(2 * k);
  upper_.resize(2 * k);
  for (std::size_t i = 0; i < k; ++i) {
    lower_[2 * i] = -box.lateral;
    upper_[2 * i] = box.lateral;
    const double t = double(i + 1) / double(k + 1);
    clip_to_box(problem.validator.flyable_bounds(),
                problem.local_start + t * (problem.local_goal - problem.local_start), encoding_.normal, lower_[2 * i],
                upper_[2 * i]);
    lower_[2 * i + 1] = -box.down;
    upper_[2 * i + 1] = box.up;
  }
}

std::vector<std::vector<double>> DetourSearchSpace::initial_members(std::size_t members, std::uint64_t seed) const {
  if (!encoding_.base_points.empty()) return lattice_members(members, lower_, upper_, seed);
  return uavplan::initial_members(members, encoding_.waypoints, Box{lateral_, up_, down_}, blocked_stretch(problem_),
                                  seed);
}

namespace {

/// The horizontal window the encoding can reach (chord end points, lateral bound on
/// either side; a lattice frame's waypoints, half their legs on either side), for the
/// threat probability grid.
ThreatProbabilityGrid window_grid(const LocalProblem& p, const DetourEncoding& frame,
                                  const DeLocalReplannerOptions& o) {
  double x0 = std::min(p.local_start.x(), p.local_goal.x()), x1 = std::max(p.local_start.x(), p.local_goal.x());
  double y0 = std::min(p.local_start.y(), p.local_goal.y()), y1 = std::max(p.local_start.y(), p.local_goal.y());
  double reach = offset_box(p, o).lateral + p.map.resolution_m();
  if (!frame.base_points.empty()) {
    reach = p.map.resolution_m();
    Vec3 previous = p.local_start;
    for (const Vec3& b : frame.base_points) {
      x0 = std::min(x0, b.x()), x1 = std::max(x1, b.x()), y0 = std::min(y0, b.y()), y1 = std::max(y1, b.y());
      reach = std::max(reach, 0.5 * (horizontal(b) - horizontal(previous)).norm() + p.map.resolution_m());
      previous = b;
    }
  }
  // No further than a node past the map's edge: every offset the frame can reach is inside
  // the flyable bounds (clip_to_box), and outside them the grid would only be allocated.
  const MapBounds map = p.map.bounds().grown(p.map.resolution_m());
  return ThreatProbabilityGrid(p.map, std::max(x0 - reach, map.x_min_m), std::min(x1 + reach, map.x_max_m),
                               std::max(y0 - reach, map.y_min_m), std::min(y1 + reach, map.y_max_m),
                               p.map.resolution_m());
}

}  // namespace

DetourObjective::DetourObjective(const LocalProblem& p, const DetourEncoding& frame, const DeLocalReplannerOptions& o)
    : p_(p),
      frame_(frame),
      limits_(p.validator.limits()),
      map_(p.map),
      radii_(p.validator.radii()),
      clearance_m_(p.validator.required_clearance_m()),
      allowance_m_(p.validator.band_allowance_m()),
      points_(frame.waypoints + 4),
      threat_(window_grid(p, frame, o)) {
  step_m_ = o.coarse_step_m > 0.0 ? o.coarse_step_m : p.map.resolution_m();
  exposure_step_m_ = o.exposure_step_m > 0.0 ? o.exposure_step_m : 4.0 * step_m_;
  weight_ = o.penalty_weight;
  angle_m_ = o.angle_penalty_m_per_rad;
  margin_m_ = o.coarse_clearance_margin_m;
  const double chord = (p.local_goal - p.local_start).norm();
  offset_ = o.penalty_offset_m > 0.0 ? o.penalty_offset_m : chord;
  points_.front() = p.approach_from;
  points_.back() = p.depart_to;
  corners_.reserve(points_.size());
  floor_points_.reserve(points_.size());
  // The skip below is exact only for a positive limit under 90 degrees and a finite
  // weight (0 x an infinite weight is NaN, which the old arithmetic kept).
  skip_climb_ = limits_.max_climb_rad > 0.0 && limits_.max_climb_rad < 1.5 && std::isfinite(angle_m_);
  climb_grade_ = skip_climb_ ? 0.999 * std::tan(limits_.max_climb_rad) : 0.0;
}

double DetourObjective::operator()(std::span<const double> x, double cutoff) {
  const double f = evaluate(x, cutoff);
  best_ = std::min(best_, f);
  return f;
}

double DetourObjective::evaluate(std::span<const double> x, double cutoff) {
  // A non-finite offset (another optimiser's candidate) has no detour to judge; its legs'
  // sample counts would be ceil(NaN).
  for (const double v : x) {
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
  }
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
    // atan2 only where the climb may exceed the limit: below a grade a part in a
    // thousand under it, the excess is 0 whatever atan2 rounds to.
    const double dz = std::abs(b.z() - a.z());
    if (!skip_climb_ || !(dz <= climb_grade_ * (horizontal(b) - horizontal(a)).norm())) {
      const double climb = TrajectoryValidator::climb_angle_rad(a, b);
      violation += angle_m_ * std::max(0.0, climb - limits_.max_climb_rad);
    }
  }
  // Turns at local_start .. local_goal, the two joins with the reference included, and
  // what the flyable path adds there (SPEC §4.1): the fillet and pitch transition must
  // fit in their share of each leg, and the fillet's middle (the point that cuts the corner
  // most) must clear the floor. The fillets' floors are asked in one call; the terms are
  // then added corner by corner, in the order a single pass would add them.
  corners_.clear();
  floor_points_.clear();
  for (std::size_t i = 1; i <= n; ++i) {
    const Vec3& a = points_[i - 1];
    const Vec3& b = points_[i];
    const Vec3& c = points_[i + 1];
    const CornerExtent e = corner_extent(a, b, c, radii_);
    // corner_extent's turn is turn_angle_rad's (the same atan2) wherever both legs have
    // a horizontal direction; it is 0 below 1e-9 m, where turn_angle_rad still measures.
    const double before = (horizontal(b) - horizontal(a)).norm();
    const double after = (horizontal(c) - horizontal(b)).norm();
    const double turn =
        before >= 1e-9 && after >= 1e-9 ? std::abs(e.turn_rad) : TrajectoryValidator::turn_angle_rad(a, b, c);
    CornerTerms t;
    t.turn = angle_m_ * std::max(0.0, turn - limits_.max_turn_rad);
    // The approach leg has no fillet at its far end (it is where the vehicle is), so the
    // first corner may use all of it; every other leg is shared by two corners.
    const double half = std::min(i == 1 ? before : 0.5 * before, 0.5 * after);
    t.fit = std::max(0.0, std::max(e.tangent_m, e.transition_m) - half);
    if (const auto mid = fillet_middle(a, b, c, e)) {
      t.floor_index = floor_points_.size();
      floor_points_.push_back(*mid);
    }
    corners_.push_back(t);
  }
  shortfalls_.resize(floor_points_.size());
  map_.clearance_shortfalls_m(floor_points_, clearance_m_ + margin_m_, shortfalls_);
  for (const CornerTerms& t : corners_) {
    violation += t.turn;
    violation += t.fit;
    if (t.floor_index != no_floor) { violation += shortfalls_[t.floor_index]; }
  }
  violation += std::max(0.0, length - p_.max_length_m);
  // Bounds are a box and an above-datum ceiling a plane: checking waypoints is exact. The
  // box is the validator's, the map less the tracking allowance on every side: against the
  // map's own edge a detour that hugged it passed here and was refused at the end.
  const MapBounds& box = p_.validator.flyable_bounds();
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
  if (!(violation + sampled > 0.0)) ++feasible_;
  return fitness;
}

/// Samples a leg (its end point only for the last leg, so shared waypoints count once).
void DetourObjective::sample_leg(const Vec3& a, const Vec3& b, bool include_end, double& exposure, double& violation) {
  const double len = (b - a).norm();
  const auto cells = std::max<std::size_t>(1, std::size_t(std::ceil(len / step_m_)));
  const double ds = len / double(cells);
  const std::size_t samples = include_end ? cells + 1 : cells;
  const bool above_ground = limits_.ceiling.reference == Ceiling::Reference::AboveGround;
  const bool exposure_counts = p_.cost.weights().exposure != 0.0;
  // One bound of the floor over the leg's box (grown by a metre) settles every sample's
  // clearance when the leg stays above it by the clearance and a micrometre for the
  // bilinear's rounding: each sample's deficit is then exactly 0, as the walk would find.
  const MapBounds box =
      MapBounds{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())}.grown(
          1.0);
  const bool floor_clear = map_.floor_upper_bound_m(box) + clearance_m_ + margin_m_ + 1e-6 <= std::min(a.z(), b.z());
  const bool zones = !map_.no_fly_zones().empty();
  if (floor_clear && !zones && !above_ground) {
    if (exposure_counts) exposure += leg_exposure(a, b, len);
    return;
  }
  floor_points_.resize(samples);
  for (std::size_t k = 0; k < samples; ++k) floor_points_[k] = a + (double(k) / double(cells)) * (b - a);
  if (!floor_clear) {
    // The whole leg's clearance in one map call (the same values as a call per sample).
    shortfalls_.resize(samples);
    map_.clearance_shortfalls_m(floor_points_, clearance_m_ + margin_m_, shortfalls_);
  }
  for (std::size_t k = 0; k < samples; ++k) {
    const Vec3& q = floor_points_[k];
    // Integrated deficit in units of one sample step: depth and extent both count.
    if (!floor_clear) violation += shortfalls_[k] * ds / step_m_;
    if (zones && map_.no_fly_zone_at(q, allowance_m_) != nullptr) violation += ds;
    if (above_ground) {
      violation +=
          std::max(0.0, q.z() - map_.low_ground_height_m(q.x(), q.y()) - (limits_.ceiling.value_m - allowance_m_));
    }
  }
  if (exposure_counts) exposure += leg_exposure(a, b, len);
}

/// The middle of the fillet at b, where the flown arc is farthest inside the corner, at
/// the altitude of the pitch transition there; none without a fillet.
std::optional<Vec3> DetourObjective::fillet_middle(const Vec3& a, const Vec3& b, const Vec3& c,
                                                   const CornerExtent& e) const {
  if (e.tangent_m <= 0.0) return std::nullopt;
  const Vec2 d_in = (horizontal(b) - horizontal(a)).normalized();
  const Vec2 d_out = (horizontal(c) - horizontal(b)).normalized();
  const Vec2 inside = d_out - d_in;
  if (inside.norm() < 1e-9) return std::nullopt;
  const double half_turn = 0.5 * std::abs(e.turn_rad);
  // Below 3 rad the turn is not capped, so corner_extent's tan is this one.
  const double tan_half = std::abs(e.turn_rad) <= 3.0 ? e.tan_half_turn : std::tan(half_turn);
  const double radius = e.tangent_m / tan_half;
  const Vec2 mid = horizontal(b) + radius * (1.0 / std::cos(half_turn) - 1.0) * inside.normalized();
  const double g_in = (b.z() - a.z()) / std::max((horizontal(b) - horizontal(a)).norm(), 1e-9);
  const double g_out = (c.z() - b.z()) / std::max((horizontal(c) - horizontal(b)).norm(), 1e-9);
  return Vec3(mid.x(), mid.y(), b.z() + 0.25 * e.transition_m * (g_out - g_in));
}

/// Midpoint rule at the exposure step, as the cost model integrates (at its own step).
double DetourObjective::leg_exposure(const Vec3& a, const Vec3& b, double len) {
  const auto cells = std::max<std::size_t>(1, std::size_t(std::ceil(len / exposure_step_m_)));
  double sum = 0.0;
  for (std::size_t k = 0; k < cells; ++k) { sum += threat_(a + ((double(k) + 0.5) / double(cells)) * (b - a)); }
  return sum * len / double(cells);
}

ValidationReport judge_local_detour(const LocalProblem& problem, std::span<const Vec3> detour) {
  return local_detail::judge_detour(problem, detour);
}

}  // namespace uavplan
