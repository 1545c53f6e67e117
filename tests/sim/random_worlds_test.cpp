// Issue 11, item 2: properties over hundreds of seeded random worlds
// (tests/support/random_world.hpp): every planner's answer is the validator's, within its
// budget; what a planner calls feasible is safe by the test's own arithmetic on the raw
// layers; missions end in a documented outcome; the same seed gives the same outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "random_world.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/reports/simulation_json.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/mission_runner.hpp"

#ifndef UAVPLAN_RANDOM_WORLDS
#define UAVPLAN_RANDOM_WORLDS 160
#endif
// The planner property runs as this many tests, each on every k-th world, so that ctest
// runs them side by side (the whole property was the longest test of the suite).
#ifndef UAVPLAN_RANDOM_WORLD_SHARDS
#define UAVPLAN_RANDOM_WORLD_SHARDS 1
#endif

namespace uavplan {
namespace {

using test::RandomWorld;
using test::WorldKind;

/// Worlds of the planner property; missions and determinism run on every k-th of them.
/// UAVPLAN_RANDOM_WORLDS_COUNT in the environment runs another number (a longer hunt).
const int world_count = [] {
  const char* env = std::getenv("UAVPLAN_RANDOM_WORLDS_COUNT");
  return env != nullptr ? std::max(1, std::atoi(env)) : UAVPLAN_RANDOM_WORLDS;
}();
constexpr int mission_every = 8;
constexpr int determinism_every = 32;
/// The first seed: worlds are seeds first_seed, first_seed + 1, ...
constexpr std::uint64_t first_seed = 1000;

/// The budgets of the planner property. The node budget is what stops a search (grid A*
/// gets a small one, so that it often runs out: a failure with a reason); the time budget
/// is still asserted honoured within a generous slack, but it never decides.
PlannerOptions property_options(std::string_view planner) {
  PlannerOptions o;
  // UAVPLAN_RANDOM_WORLDS_BUDGET_S in the environment sets another time budget. By default
  // it never decides (the slowest call is 1.3 s in Release): the node budgets do, so the
  // counts below do not depend on the machine's speed or load (issue 31 item 4).
  const char* env = std::getenv("UAVPLAN_RANDOM_WORLDS_BUDGET_S");
  o.time_budget_s = env != nullptr ? std::max(0.01, std::atof(env)) : 30.0 * UAVPLAN_TEST_TIME_SCALE;
  o.node_budget = planner == "grid-astar" ? 20'000 : 10'000;
  return o;
}
/// Generous: the machines are shared (at a load of 9 on 2 cores a 1.5 s budget was once
/// seen to return after 5.3 s of wall time, 1.1 s when replayed alone).
double time_bound_s(const PlannerOptions& o) { return 2.0 * o.time_budget_s + 5.0 * UAVPLAN_TEST_TIME_SCALE; }

RandomWorld make_world(int index) {
  const auto i = std::uint64_t(index);
  return test::make_random_world(first_seed + i, test::world_size_for(i), test::world_kind_for(i));
}
/// Each world is generated and loaded once per process, when first asked for (the
/// determinism test makes its own second copies).
const RandomWorld& world(int index) {
  static std::vector<std::optional<RandomWorld>> cache(static_cast<std::size_t>(world_count));
  std::optional<RandomWorld>& slot = cache.at(std::size_t(index));
  if (!slot) slot = make_world(index);
  return *slot;
}

std::string label(const RandomWorld& w) {
  return "world seed " + std::to_string(w.seed) + " (used " + std::to_string(w.used_seed) + ", " +
         std::string(test::to_string(w.size)) + ", " + std::string(test::to_string(w.kind)) + ")";
}

// ---------------------------------------------------------------------------------------
// The test's own arithmetic on the raw layers (never the map's code).

/// Eq. 8 in metres (0 without base terrain).
double eq8_m(const Scenario& s, double x_m, double y_m) {
  if (!s.map.base_terrain) return 0.0;
  const BaseTerrain& t = *s.map.base_terrain;
  const double u = s.map.horizontal_unit_m;
  const double x = x_m / u, y = y_m / u, r = std::hypot(x, y);
  return t.scale_m * (std::sin(y + t.a) + t.b * std::sin(x) + t.c * std::cos(t.d * r) + t.e * std::cos(y) +
                      t.f * std::sin(t.g * r) + t.offset);
}
/// Eq. 9 in metres.
double eq9_m(const Scenario& s, double x_m, double y_m) {
  double z = 0.0;
  for (const Peak& p : s.map.peaks) {
    const double a = (x_m - p.x_m) / p.x_decay_m, b = (y_m - p.y_m) / p.y_decay_m;
    z += p.height_m * std::exp(-(a * a + b * b));
  }
  return z;
}
double ground_m(const Scenario& s, double x, double y) { return std::max(eq8_m(s, x, y), eq9_m(s, x, y)); }
/// Eqs. 10-11 in metres.
double threat_sum_m(const Scenario& s, double x_m, double y_m) {
  double f = 0.0;
  const double u = s.map.horizontal_unit_m;
  for (const Threat& t : s.map.threats) {
    const double dx = (x_m - t.x_m) / u, dy = (y_m - t.y_m) / u;
    f += t.alpha / std::pow(t.b + t.c * dx * dx + t.d * dy * dy, t.n);
  }
  return f;
}

// What the map may read below eqs. 8-11, and so how far under the analytic surface a
// certified path may pass (docs/robustness.md, "Random worlds", item 3). The map's ground
// and threat grids B bound eqs. 8-11 from above at every point (architecture.md, "Bounded
// between nodes"; tests/map/conservative_map_property_test.cpp checks it), and its
// clearance floor is bilinear between nodes dilated by the margin, at or above B. So:
//
// - Directly below (h_min), no allowance: the floor at the point is at or above B there,
//   which is at or above the formula, less the threat tails the map leaves out.
// - Within the lateral margin r, the floor between nodes can lie below the exact dilation
//   D f(x) = max over the disc of radius r round x of f (with no allowance one world, seed
//   1044, was 0.25 m short). D f is a max of translates f(. + y), each of whose bilinear
//   interpolants over the cell C holding x lies under the floor's, so D f can exceed the
//   floor at x by at most the largest interpolation error of a translate: per feature the
//   smaller of h^2/8 (max |f_xx| + max |f_yy|) and the feature's oscillation, both over C
//   grown by r. They are bounded here per cell, from the coefficients, at the box point
//   nearest each feature's centre: small where the field is smooth, large only beside a
//   crest narrower than a few cells. (One bound per world, at every feature's crest, was
//   up to hundreds of metres: more than the clearance checked, so a path through a threat
//   would have passed.)

/// A horizontal box, metres.
struct Box {
  double x0, x1, y0, y1;
};

/// The grid cell holding (x, y) (nodes at x_min + i h, y_min + j h: SPEC §3's grid),
/// grown by r on every side: where the translates read in the interpolation error at x.
Box cell_box(const Scenario& s, double x, double y, double r) {
  const double h = s.map.resolution_m;
  const MapBounds& b = s.map.bounds;
  const double i = std::max(0.0, std::floor((x - b.x_min_m) / h)), j = std::max(0.0, std::floor((y - b.y_min_m) / h));
  return {b.x_min_m + i * h - r, b.x_min_m + (i + 1.0) * h + r, b.y_min_m + j * h - r, b.y_min_m + (j + 1.0) * h + r};
}

/// max |sin t| over [lo, hi].
double max_abs_sin(double lo, double hi) {
  const double pi = std::numbers::pi;
  if (hi - lo >= pi) return 1.0;
  // The first crest of |sin| (pi/2 + k pi) at or after lo.
  if (pi / 2.0 + std::ceil((lo - pi / 2.0) / pi) * pi <= hi) return 1.0;
  return std::max(std::abs(std::sin(lo)), std::abs(std::sin(hi)));
}
double max_abs_cos(double lo, double hi) {
  return max_abs_sin(lo + std::numbers::pi / 2.0, hi + std::numbers::pi / 2.0);
}

/// The coordinate of [lo, hi] nearest c, and the largest distance from c to it.
double nearest_offset(double c, double lo, double hi) { return std::clamp(c, lo, hi) - c; }
double farthest_offset(double c, double lo, double hi) { return std::max(std::abs(lo - c), std::abs(hi - c)); }

/// max over |u| in [u_near, u_far] of |4u^2 - 2| e^{-u^2} (a Gaussian's second derivative,
/// up to its scale): 2 at u = 0; for u^2 >= 1/2 below (4u^2 + 2) e^{-u^2}, which falls.
double gaussian_bend(double u_near) {
  const double s = u_near * u_near;
  return s < 0.5 ? 2.0 : std::min(2.0, (4.0 * s + 2.0) * std::exp(-s));
}

/// Eq. 8 over the box: h^2/8 (max |z_xx| + max |z_yy|), or its variation (slope bound
/// times the box's diagonal) where that is smaller (next to the formula's origin, where
/// f sin(g r) is a cone).
double base_allowance(const Scenario& s, const Box& g) {
  if (!s.map.base_terrain) return 0.0;
  const BaseTerrain& t = *s.map.base_terrain;
  const double u = s.map.horizontal_unit_m, h = s.map.resolution_m;
  const double X0 = g.x0 / u, X1 = g.x1 / u, Y0 = g.y0 / u, Y1 = g.y1 / u;
  const double r_min = std::hypot(nearest_offset(0.0, X0, X1), nearest_offset(0.0, Y0, Y1));
  // A radial term phi(r) has |phi_XX| <= max(|phi''|, |phi'| / r): c cos(d r) at most
  // |c| d^2 (|sin t| <= |t|), f sin(g r) at most max(|f| g^2, |f g| / r).
  const double radial = std::abs(t.c) * t.d * t.d +
                        std::max(std::abs(t.f) * t.g * t.g, r_min > 0.0 ? std::abs(t.f * t.g) / r_min : 1e300);
  const double zxx = std::abs(t.b) * max_abs_sin(X0, X1) + radial;
  const double zyy = max_abs_sin(Y0 + t.a, Y1 + t.a) + std::abs(t.e) * max_abs_cos(Y0, Y1) + radial;
  const double bend = h * h / 8.0 * std::abs(t.scale_m) / (u * u) * (zxx + zyy);
  const double slope =
      std::abs(t.scale_m) / u * (1.0 + std::abs(t.b) + std::abs(t.e) + std::abs(t.c * t.d) + std::abs(t.f * t.g));
  return std::min(bend, slope * std::hypot(g.x1 - g.x0, g.y1 - g.y0));
}

/// Eq. 9's sum over the box: per peak the smaller of its bend and its oscillation.
double peaks_allowance(const Scenario& s, const Box& g) {
  const double h = s.map.resolution_m;
  double sum = 0.0;
  for (const Peak& p : s.map.peaks) {
    const double sx = p.x_decay_m, sy = p.y_decay_m;
    const double a_near = nearest_offset(p.x_m, g.x0, g.x1) / sx, b_near = nearest_offset(p.y_m, g.y0, g.y1) / sy;
    const double a_far = farthest_offset(p.x_m, g.x0, g.x1) / sx, b_far = farthest_offset(p.y_m, g.y0, g.y1) / sy;
    const double ea = std::exp(-a_near * a_near), eb = std::exp(-b_near * b_near);
    const double fxx = std::abs(p.height_m) / (sx * sx) * gaussian_bend(a_near) * eb;
    const double fyy = std::abs(p.height_m) / (sy * sy) * ea * gaussian_bend(b_near);
    const double oscillation = std::abs(p.height_m) * (ea * eb - std::exp(-(a_far * a_far + b_far * b_far)));
    sum += std::min(h * h / 8.0 * (fxx + fyy), oscillation);
  }
  return sum;
}

/// What the map may leave out of eq. 11's sum: a tail per threat
/// (EquivalentDigitalMap::threat_tail_bound_m).
double threat_tails(const Scenario& s) {
  return double(s.map.threats.size()) * 0.5 / double(EquivalentDigitalMap::max_threats_within_cutoff);
}

/// Eqs. 10-11 over the box: per threat the smaller of its bend and its oscillation, plus
/// the tails. For f = alpha / D^n, D = b + c X^2 + d Y^2: f_XX = alpha n c D^{-n-1}
/// (4 (n + 1) q - 2), q = c X^2 / D in [0, q_max], D at least its value nearest the centre.
double threats_allowance(const Scenario& s, const Box& g) {
  const double u = s.map.horizontal_unit_m, h = s.map.resolution_m;
  double sum = 0.0;
  for (const Threat& t : s.map.threats) {
    const double xn = nearest_offset(t.x_m, g.x0, g.x1) / u, yn = nearest_offset(t.y_m, g.y0, g.y1) / u;
    const double xf = farthest_offset(t.x_m, g.x0, g.x1) / u, yf = farthest_offset(t.y_m, g.y0, g.y1) / u;
    const double d_min = t.b + t.c * xn * xn + t.d * yn * yn, d_max = t.b + t.c * xf * xf + t.d * yf * yf;
    const double qx = t.c * xf * xf / (t.b + t.c * xf * xf + t.d * yn * yn);
    const double qy = t.d * yf * yf / (t.b + t.c * xn * xn + t.d * yf * yf);
    const double lead = std::abs(t.alpha) * t.n / std::pow(d_min, t.n + 1.0) / (u * u);
    const double fxx = lead * t.c * std::max(2.0, 4.0 * (t.n + 1.0) * qx - 2.0);
    const double fyy = lead * t.d * std::max(2.0, 4.0 * (t.n + 1.0) * qy - 2.0);
    const double oscillation = std::abs(t.alpha) * (std::pow(d_min, -t.n) - std::pow(d_max, -t.n));
    sum += std::min(h * h / 8.0 * (fxx + fyy), oscillation);
  }
  return sum + threat_tails(s);
}

/// The allowances of the lateral check at (x, y) with margin r, metres.
struct Allowance {
  double ground_m = 0.0;
  double threat_m = 0.0;
};
Allowance lateral_allowance(const Scenario& s, double x, double y, double r) {
  const Box g = cell_box(s, x, y, r);
  // The ground is max(eq. 8, eq. 9) (0 without either): a max of translates of both.
  return {std::max(base_allowance(s, g), peaks_allowance(s, g)), s.map.threats.empty() ? 0.0 : threats_allowance(s, g)};
}

double box_distance(const Building& b, const Vec2& p) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& v : b.footprint) {
    x0 = std::min(x0, v.x());
    x1 = std::max(x1, v.x());
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
  }
  return std::hypot(std::max({x0 - p.x(), 0.0, p.x() - x1}), std::max({y0 - p.y(), 0.0, p.y() - y1}));
}

/// Horizontal distance from p to a zone's footprint (0 inside): even-odd rule and
/// segment distances for polygons.
double zone_distance(const NoFlyZone& z, const Vec2& p) {
  if (z.shape == NoFlyZone::Shape::Circle) return std::max(0.0, (p - z.centre).norm() - z.radius_m);
  bool inside = false;
  double best = std::numeric_limits<double>::infinity();
  const auto& v = z.polygon;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Vec2 a = v[j], b = v[i];
    if ((b.y() > p.y()) != (a.y() > p.y()) && p.x() < (a.x() - b.x()) * (p.y() - b.y()) / (a.y() - b.y()) + b.x())
      inside = !inside;
    const Vec2 ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return inside ? 0.0 : best;
}

/// Rounding: the test's and the map's evaluations of the same formula may differ in
/// their last bits.
constexpr double rounding_m = 1e-6;

/// The worst amount (metres) by which a sampled path breaks each safety rule; <= 0: kept.
struct SafetyMeasure {
  // Under h_min (+ tracking tolerance) directly below, and within the lateral margin.
  double terrain_below_m = -1e300, threat_below_m = -1e300, terrain_m = -1e300, threat_m = -1e300;
  double building_m = -1e300, zone_m = -1e300, ceiling_m = -1e300, bounds_m = -1e300;
  /// The largest lateral allowances used (lateral_allowance), metres.
  double ground_allowance_m = 0.0, threat_allowance_m = 0.0;
  std::string where;
  std::size_t samples = 0;
};

/// Samples the path every step_m and checks it against the raw layers: clearance of
/// h_min + tracking tolerance (what a plan is certified with) above the analytic ground
/// and threat sum directly below (less the threat tails only) and within the certified
/// lateral margin (less the cell's allowance), and above every building roof within the
/// margin; outside every zone grown by that margin within its band widened by the tracking
/// tolerance; under an above-datum ceiling less the tolerance.
SafetyMeasure measure_safety(const Scenario& s, const std::vector<Vec3>& samples) {
  const VehicleLimits& v = s.vehicle;
  const double need = v.min_clearance_m + v.tracking_tolerance_m;
  const double margin = v.min_lateral_clearance_m + v.tracking_tolerance_m;
  const bool threats = !s.map.threats.empty();
  const double tails = threat_tails(s);
  const MapBounds& b = s.map.bounds;
  SafetyMeasure m;
  auto worst = [&](double& slot, double amount, const Vec3& p, const char* what) {
    if (amount > slot) {
      slot = amount;
      if (amount > 0.0) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s %.3f m at (%.1f, %.1f, %.1f)", what, amount, p.x(), p.y(), p.z());
        m.where = buf;
      }
    }
  };
  for (const Vec3& p : samples) {
    ++m.samples;
    const Vec2 q(p.x(), p.y());
    worst(m.terrain_below_m, ground_m(s, p.x(), p.y()) + need - rounding_m - p.z(), p,
          "below h_min over the ground by");
    if (threats) {
      worst(m.threat_below_m, threat_sum_m(s, p.x(), p.y()) + need - tails - rounding_m - p.z(), p,
            "below h_min over the threat field by");
    }
    // The ground and the threat field within the lateral margin (SPEC §4.1: no slope
    // within it): rings at half and the full margin.
    if (margin > 1e-3) {
      double ground_near = -1e300, threat_near = -1e300;
      for (int k = 0; k < 12; ++k) {
        const double t = 2.0 * std::numbers::pi * k / 12.0;
        for (double r : {0.5 * margin, margin - 1e-3}) {
          const double x = p.x() + r * std::cos(t), y = p.y() + r * std::sin(t);
          ground_near = std::max(ground_near, ground_m(s, x, y));
          if (threats) threat_near = std::max(threat_near, threat_sum_m(s, x, y));
        }
      }
      const Allowance a = lateral_allowance(s, p.x(), p.y(), margin);
      m.ground_allowance_m = std::max(m.ground_allowance_m, a.ground_m);
      m.threat_allowance_m = std::max(m.threat_allowance_m, a.threat_m);
      worst(m.terrain_m, ground_near + need - a.ground_m - rounding_m - p.z(), p,
            "terrain clearance within the margin short by");
      if (threats) {
        worst(m.threat_m, threat_near + need - a.threat_m - rounding_m - p.z(), p,
              "threat clearance within the margin short by");
      }
    }
    for (const Building& bd : s.map.buildings) {
      if (box_distance(bd, q) < margin - 1e-6)
        worst(m.building_m, bd.height_m + need - p.z(), p, "building clearance short by");
    }
    for (const NoFlyZone& z : s.map.no_fly_zones) {
      const double inward = margin - zone_distance(z, q);  // > 0: within the grown footprint
      if (inward <= 1e-6) continue;
      const double below_top = z.ceiling_m + v.tracking_tolerance_m - p.z();
      const double above_floor = p.z() - (z.floor_m - v.tracking_tolerance_m);
      if (below_top > 1e-6 && above_floor > 1e-6)
        worst(m.zone_m, std::min({inward, below_top, above_floor}), p, "inside a zone by");
    }
    if (v.ceiling.reference == Ceiling::Reference::AboveDatum)
      worst(m.ceiling_m, p.z() - (v.ceiling.value_m - v.tracking_tolerance_m), p, "above the ceiling by");
    worst(m.bounds_m, std::max({b.x_min_m - p.x(), p.x() - b.x_max_m, b.y_min_m - p.y(), p.y() - b.y_max_m}), p,
          "outside the bounds by");
  }
  return m;
}

/// Tolerance on exact geometry (buildings, zones, ceiling, bounds): rounding only.
constexpr double exact_tolerance_m = 1e-6;

// ---------------------------------------------------------------------------------------

TEST(RandomWorlds, TheGeneratorIsDeterministicAndEveryWorldLoads) {
  std::map<WorldKind, int> kinds;
  std::size_t refusals = 0, refused_worlds = 0;
  for (int i = 0; i < world_count; ++i) {
    const RandomWorld& w = world(i);
    ++kinds[w.kind];
    refusals += w.refusals;
    refused_worlds += w.refusals > 0;
    // The same seed writes the same text, and the text loads (make_random_world asserts it).
    EXPECT_EQ(w.yaml, test::random_world_yaml(w.used_seed, w.size, w.kind)) << label(w);
    const RandomWorld again = make_world(i);
    EXPECT_EQ(again.used_seed, w.used_seed) << label(w);
    EXPECT_EQ(again.refusals, w.refusals) << label(w);
    if (w.kind == WorldKind::WalledIn) {
      EXPECT_EQ(w.scenario.vehicle.ceiling.reference, Ceiling::Reference::AboveDatum) << label(w);
    }
  }
  EXPECT_GT(kinds[WorldKind::Easy], 0);
  EXPECT_GT(kinds[WorldKind::Cluttered], 0);
  EXPECT_GT(kinds[WorldKind::WalledIn], 0);
  RecordProperty("worlds", world_count);
  RecordProperty("start_goal_refusals", int(refusals));
  RecordProperty("worlds_with_refusals", int(refused_worlds));
  std::printf("[ worlds   ] %d worlds; the loader refused %zu starts/goals (in %zu worlds) before accepting\n",
              world_count, refusals, refused_worlds);
}

TEST(RandomWorlds, TheIndependentCheckBitesOnPointsInsideEachLayer) {
  // The safety check of the planner property must be able to fail: points on the
  // ground, at a roof, at a zone's centre and above the ceiling of a generated world.
  int checked = 0;
  for (int i = 0; i < world_count && checked == 0; ++i) {
    const Scenario& s = world(i).scenario;
    if (s.map.no_fly_zones.empty() || s.map.buildings.empty() ||
        s.vehicle.ceiling.reference != Ceiling::Reference::AboveDatum)
      continue;
    const Building& b = s.map.buildings.front();
    Vec2 c = Vec2::Zero();
    for (const Vec2& v : b.footprint) c += v / double(b.footprint.size());
    const NoFlyZone& z = s.map.no_fly_zones.front();
    const Vec2 zc = z.shape == NoFlyZone::Shape::Circle ? z.centre : z.polygon.front();
    const double zone_z = std::isfinite(z.floor_m) ? z.floor_m + 1.0 : std::min(z.ceiling_m - 1.0, 0.0);
    EXPECT_GT(measure_safety(s, {Vec3(s.start.x(), s.start.y(), ground_m(s, s.start.x(), s.start.y()) - 100.0)})
                  .terrain_below_m,
              0.0);
    EXPECT_GT(measure_safety(s, {Vec3(c.x(), c.y(), b.height_m)}).building_m, 0.0);
    EXPECT_GT(measure_safety(s, {Vec3(zc.x(), zc.y(), zone_z)}).zone_m, 0.0);
    EXPECT_GT(measure_safety(s, {Vec3(s.start.x(), s.start.y(), s.vehicle.ceiling.value_m + 1.0)}).ceiling_m, 0.0);
    EXPECT_GT(measure_safety(s, {Vec3(s.map.bounds.x_min_m - 1.0, s.start.y(), s.start.z())}).bounds_m, 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 1) << "no generated world has a zone, a building and an above-datum ceiling";
  // On the threat-equivalent ground itself, at every threat's centre: below h_min by all
  // of it, less the tails (the global allowance of before let such points pass).
  int threats = 0;
  for (int i = 0; i < world_count; ++i) {
    const Scenario& s = world(i).scenario;
    for (const Threat& t : s.map.threats) {
      const double on_the_field = threat_sum_m(s, t.x_m, t.y_m);
      const SafetyMeasure m = measure_safety(s, {Vec3(t.x_m, t.y_m, on_the_field)});
      EXPECT_NEAR(m.threat_below_m, s.vehicle.min_clearance_m + s.vehicle.tracking_tolerance_m, 0.01)
          << label(world(i));
      ++threats;
    }
  }
  EXPECT_GT(threats, 0);
}

/// A hand-built world for the checker's own cases: no ground layer (flat at 0), 100 m
/// cells, kilometre units, h_min 40 m, tracking 5 m, lateral 20 m (margin 25, need 45).
Scenario hand_built_world() {
  Scenario s;
  s.map.bounds = MapBounds{0.0, 2000.0, 0.0, 2000.0};
  s.map.resolution_m = 100.0;
  s.map.horizontal_unit_m = 1000.0;
  s.vehicle.min_clearance_m = 40.0;
  s.vehicle.tracking_tolerance_m = 5.0;
  s.vehicle.min_lateral_clearance_m = 20.0;
  return s;
}

/// The checker at z = threshold +- 1 cm over (x, y): `amount` picks the measure.
template <class Amount>
void expect_just_inside_and_just_outside(const Scenario& s, double x, double y, double threshold, Amount amount,
                                         const char* what) {
  const SafetyMeasure inside = measure_safety(s, {Vec3(x, y, threshold + 0.01)});
  const SafetyMeasure outside = measure_safety(s, {Vec3(x, y, threshold - 0.01)});
  EXPECT_NEAR(amount(inside), -0.01, 1e-6) << what << ", 1 cm inside: " << inside.where;
  EXPECT_NEAR(amount(outside), 0.01, 1e-6) << what << ", 1 cm outside";
  // Just inside, nothing else bites either (the case is about this one measure).
  for (double other : {inside.terrain_below_m, inside.threat_below_m, inside.terrain_m, inside.threat_m})
    EXPECT_LE(other, 0.0) << what << ": " << inside.where;
}

TEST(RandomWorlds, TheThreatCheckPassesJustInsideItsMarginAndFailsJustOutside) {
  Scenario s = hand_built_world();
  Threat t;  // 300 m at its centre, half of it 320 m away
  t.x_m = 1000.0, t.y_m = 1000.0, t.alpha = 300.0, t.b = 1.0, t.c = 4.0, t.d = 4.0, t.n = 2.0;
  s.map.threats = {t};
  const double need = 45.0, margin = 25.0, tails = 0.5 / double(EquivalentDigitalMap::max_threats_within_cutoff);
  auto field = [&](double x, double y) {
    const double dx = (x - 1000.0) / 1000.0, dy = (y - 1000.0) / 1000.0;
    return 300.0 / std::pow(1.0 + 4.0 * dx * dx + 4.0 * dy * dy, 2.0);
  };
  // Below h_min, over the centre: no allowance but the tail.
  expect_just_inside_and_just_outside(
      s, 1000.0, 1000.0, field(1000.0, 1000.0) + need - tails - rounding_m,
      [](const SafetyMeasure& m) { return m.threat_below_m; }, "over the centre");
  // Within the margin, on the flank 300 m west of the centre: the ring's point nearest the
  // centre reads the field there, less the cell's allowance. Cell [700, 800] x [1000, 1100]
  // grown by 25 m: D >= 1 + 4 (0.175^2) = 1.1225 in it, so |f_xx|, |f_yy| <= 300 * 2 * 4 *
  // 2 / 1.1225^3 / 1000^2 per m^2, and h^2/8 times their sum is 8.48 m (less than the
  // threat's variation over the box, 102 m).
  const double x = 700.0, y = 1000.0;
  const double allowance = 100.0 * 100.0 / 8.0 * 2.0 * (300.0 * 2.0 * 4.0 * 2.0 / std::pow(1.1225, 3.0) / 1e6) + tails;
  EXPECT_NEAR(lateral_allowance(s, x, y, margin).threat_m, allowance, 1e-9);
  const double lateral = field(x + margin - 1e-3, y) + need - allowance - rounding_m;
  ASSERT_GT(lateral, field(x, y) + need + 1.0) << "the case must be one of the margin, not of the point below";
  expect_just_inside_and_just_outside(
      s, x, y, lateral, [](const SafetyMeasure& m) { return m.threat_m; }, "on the flank");
  // Not vacuous: level with the field beside (no clearance left within the margin) fails.
  EXPECT_GT(measure_safety(s, {Vec3(x, y, field(x + margin - 1e-3, y))}).threat_m, need / 2.0);
}

TEST(RandomWorlds, TheTerrainCheckPassesJustInsideItsMarginAndFailsJustOutside) {
  Scenario s = hand_built_world();
  Peak p;  // 300 m, decaying over 500 m
  p.x_m = 1000.0, p.y_m = 1000.0, p.height_m = 300.0, p.x_decay_m = 500.0, p.y_decay_m = 500.0;
  s.map.peaks = {p};
  const double need = 45.0, margin = 25.0;
  auto ground = [&](double x, double y) {
    const double a = (x - 1000.0) / 500.0, b = (y - 1000.0) / 500.0;
    return 300.0 * std::exp(-(a * a + b * b));
  };
  expect_just_inside_and_just_outside(
      s, 1000.0, 1000.0, ground(1000.0, 1000.0) + need - rounding_m,
      [](const SafetyMeasure& m) { return m.terrain_below_m; }, "over the top");
  // 300 m west of the top, cell [700, 800] x [1000, 1100] grown by 25 m: nearest the top
  // at a = 0.35 (a^2 < 1/2: the bend's bound 2), b = 0; farthest a = 0.65, b = 0.25. The
  // bend h^2/8 * 300 * (2 + e^{-0.35^2} * 2) / 500^2 = 5.65 m, below the variation (80.7 m).
  const double x = 700.0, y = 1000.0;
  const double allowance = 100.0 * 100.0 / 8.0 * 300.0 * (2.0 + std::exp(-0.35 * 0.35) * 2.0) / (500.0 * 500.0);
  EXPECT_NEAR(lateral_allowance(s, x, y, margin).ground_m, allowance, 1e-9);
  const double lateral = ground(x + margin - 1e-3, y) + need - allowance - rounding_m;
  ASSERT_GT(lateral, ground(x, y) + need + 1.0) << "the case must be one of the margin, not of the point below";
  expect_just_inside_and_just_outside(
      s, x, y, lateral, [](const SafetyMeasure& m) { return m.terrain_m; }, "on the flank");
  EXPECT_GT(measure_safety(s, {Vec3(x, y, ground(x + margin - 1e-3, y))}).terrain_m, need / 2.0);
}

TEST(RandomWorlds, TheAllowanceIsLargeOnlyBesideACrestNarrowerThanTheCells) {
  // A threat 300 m high, half of it within 50 m of its centre: beside it the map's floor
  // may truly read tens of metres low between nodes; 900 m away, not a centimetre.
  Scenario s = hand_built_world();
  Threat t;
  t.x_m = 1000.0, t.y_m = 1000.0, t.alpha = 300.0, t.b = 1.0, t.c = 400.0, t.d = 400.0, t.n = 1.0;
  s.map.threats = {t};
  const double near = lateral_allowance(s, 1050.0, 1050.0, 25.0).threat_m;
  const double far = lateral_allowance(s, 1950.0, 1950.0, 25.0).threat_m;
  EXPECT_GT(near, 45.0);
  EXPECT_LE(near, 300.0 + 1e-9);  // never more than the threat's height (its variation)
  EXPECT_LT(far, 0.01);
}

struct PlannerTally {
  int feasible = 0, infeasible_found = 0, failed = 0, checked_safe = 0;
  std::map<std::string, int> statuses;
  double slowest_s = 0.0;
  SafetyMeasure worst;
};

class RandomWorldShard : public ::testing::TestWithParam<int> {};

/// Feasible paths per planner and shard in the Release build's 160 worlds (25 Dec 2026);
/// -1 for any other draw (the sanitizers' 12 worlds, UAVPLAN_RANDOM_WORLDS_COUNT).
int pinned_feasible(int shard, const std::string& planner) {
  if (world_count != 160 || UAVPLAN_RANDOM_WORLD_SHARDS != 4) return -1;
  static const std::map<std::string, std::array<int, 4>> counts{{"grid-astar", {20, 13, 17, 11}},
                                                                {"improved-sparse-astar", {38, 36, 37, 20}},
                                                                {"refined-sparse-astar", {38, 38, 38, 20}},
                                                                {"sparse-astar", {38, 36, 37, 20}}};
  const auto it = counts.find(planner);
  return it == counts.end() || shard < 0 || shard >= 4 ? -1 : it->second[std::size_t(shard)];
}

TEST_P(RandomWorldShard, EveryPlannerAnswersWithTheValidatorsVerdictWithinItsBudgetAndFeasibleMeansSafe) {
  std::map<std::string, PlannerTally> tally;
  const int shard = GetParam();
  // UAVPLAN_RANDOM_WORLDS_ONLY=index in the environment replays one world (a failure's).
  const char* only = std::getenv("UAVPLAN_RANDOM_WORLDS_ONLY");
  for (int i = 0; i < world_count; ++i) {
    if (i % UAVPLAN_RANDOM_WORLD_SHARDS != shard || (only != nullptr && i != std::atoi(only))) continue;
    const RandomWorld w = only != nullptr ? make_world(i) : world(i);
    const Scenario& s = w.scenario;
    const EquivalentDigitalMap map = planning_map(s);
    const TrajectoryValidator validator(map, s.vehicle);
    const CostModel cost(map, s.cost);
    const double l_max = s.vehicle.resolved_max_range_m(s.start, s.goal);
    const PlanningProblem problem{map, s.vehicle, validator, cost, s.start, s.goal, l_max};
    for (const std::string& name : global_planner_names()) {
      const auto planner = make_global_planner(name);
      const PlannerOptions options = property_options(name);
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      const PlanResult r = planner->plan(problem, options);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      PlannerTally& t = tally[name];
      t.slowest_s = std::max(t.slowest_s, wall);
      ++t.statuses[std::string(to_string(r.status))];
      const std::string where = label(w) + ", " + name + ", status " + std::string(to_string(r.status));
      EXPECT_LE(wall, time_bound_s(options))
          << where << ": the time budget was " << options.time_budget_s << " s (" << cpu << " s of processor time)";
      if (!r.found()) {
        ++t.failed;
        EXPECT_FALSE(r.reason.empty()) << where << ": a failure without a reason";
        EXPECT_FALSE(r.feasible()) << where;
        continue;
      }
      ASSERT_GE(r.trajectory.size(), 2u) << where;
      EXPECT_EQ(r.trajectory.points.front(), s.start) << where;
      EXPECT_EQ(r.trajectory.points.back(), s.goal) << where;
      // The verdict must be the validator's: judge the returned waypoints again.
      const ValidationReport again = validator.validate(r.trajectory.points, l_max);
      EXPECT_TRUE(r.verdict.validated) << where;
      if (r.feasible()) {
        EXPECT_TRUE(again.feasible()) << where << ": the planner says feasible, the validator finds "
                                      << again.violations.size() << " violations, the first "
                                      << (again.violations.empty() ? std::string("-")
                                                                   : std::string(to_string(again.violations[0].kind)));
      }
      EXPECT_EQ(r.verdict.feasible(), again.feasible()) << where;
      EXPECT_EQ(r.verdict.violations.size(), again.violations.size()) << where;
      if (!r.feasible()) {
        ++t.infeasible_found;
        continue;
      }
      ++t.feasible;
      EXPECT_NE(w.kind, WorldKind::WalledIn) << where << ": a feasible path into a walled-in goal";
      // Independent safety: the certified flyable path sampled densely (the path the
      // verdict is about; the planner's own, compared with the validator's).
      ASSERT_FALSE(r.path.empty()) << where;
      EXPECT_NEAR(r.path.length_m(), validator.path_of(r.trajectory.points).length_m(), 1e-6) << where;
      const double step = std::min(5.0, s.map.resolution_m / 10.0);
      const SafetyMeasure m = measure_safety(s, r.path.densify(step));
      ++t.checked_safe;
      EXPECT_LE(m.terrain_below_m, 0.0) << where << ": " << m.where;
      EXPECT_LE(m.threat_below_m, 0.0) << where << ": " << m.where;
      EXPECT_LE(m.terrain_m, 0.0) << where << ": " << m.where;
      EXPECT_LE(m.threat_m, 0.0) << where << ": " << m.where;
      EXPECT_LE(m.building_m, exact_tolerance_m) << where << ": " << m.where;
      EXPECT_LE(m.zone_m, exact_tolerance_m) << where << ": " << m.where;
      EXPECT_LE(m.ceiling_m, exact_tolerance_m) << where << ": " << m.where;
      EXPECT_LE(m.bounds_m, exact_tolerance_m) << where << ": " << m.where;
      t.worst.terrain_below_m = std::max(t.worst.terrain_below_m, m.terrain_below_m);
      t.worst.threat_below_m = std::max(t.worst.threat_below_m, m.threat_below_m);
      t.worst.ground_allowance_m = std::max(t.worst.ground_allowance_m, m.ground_allowance_m);
      t.worst.threat_allowance_m = std::max(t.worst.threat_allowance_m, m.threat_allowance_m);
      t.worst.terrain_m = std::max(t.worst.terrain_m, m.terrain_m);
      t.worst.threat_m = std::max(t.worst.threat_m, m.threat_m);
      t.worst.building_m = std::max(t.worst.building_m, m.building_m);
      t.worst.zone_m = std::max(t.worst.zone_m, m.zone_m);
      t.worst.samples += m.samples;
    }
  }
  if (tally.empty()) GTEST_SKIP() << "no world falls in shard " << shard << " (world count " << world_count << ")";
  for (const auto& [name, t] : tally) {
    std::string statuses;
    for (const auto& [status, count] : t.statuses) statuses += " " + status + "=" + std::to_string(count);
    auto shown = [](double v) { return v < -1e299 ? std::string("none near") : std::to_string(v); };
    std::printf(
        "[ planner  ] %-22s feasible %d, found-infeasible %d, failed %d (%s ); slowest call %.3f s; "
        "%zu samples checked, worst margins (m, <= 0 kept): below h_min over terrain %s threat %s, within the "
        "margin terrain %s threat %s, building %s zone %s; largest allowance within the margin: ground %.3f m, "
        "threat %.3f m\n",
        name.c_str(), t.feasible, t.infeasible_found, t.failed, statuses.c_str(), t.slowest_s, t.worst.samples,
        shown(t.worst.terrain_below_m).c_str(), shown(t.worst.threat_below_m).c_str(), shown(t.worst.terrain_m).c_str(),
        shown(t.worst.threat_m).c_str(), shown(t.worst.building_m).c_str(), shown(t.worst.zone_m).c_str(),
        t.worst.ground_allowance_m, t.worst.threat_allowance_m);
    RecordProperty(name + "_feasible", t.feasible);
    RecordProperty(name + "_failed", t.failed);
    // Easy worlds are easy: every planner must find feasible paths in some of them.
    if (only == nullptr) {
      EXPECT_GT(t.feasible, 0) << name << " (shard " << shard << " of " << UAVPLAN_RANDOM_WORLD_SHARDS << ")";
    }
    // The Release draw's counts, pinned (node budgets decide, never the clock): a change
    // that finds fewer feasible paths fails here, one that finds more updates the table
    // and says why in its commit.
    if (const int pinned = pinned_feasible(shard, name);
        pinned >= 0 && only == nullptr && std::getenv("UAVPLAN_RANDOM_WORLDS_BUDGET_S") == nullptr) {
      EXPECT_EQ(t.feasible, pinned) << name << " (shard " << shard << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RandomWorlds, RandomWorldShard, ::testing::Range(0, UAVPLAN_RANDOM_WORLD_SHARDS));

bool documented(MissionStatus s) {
  switch (s) {
    case MissionStatus::GoalReached:
    case MissionStatus::MissedGoal:
    case MissionStatus::TimeLimit:
    case MissionStatus::Crashed:
    case MissionStatus::Holding:
    case MissionStatus::ReturnedToStart: return true;
  }
  return false;
}

/// Budgets where the clock never decides (what is tested is the outcome and its
/// reproducibility): the searches stop on their node budgets and DE on its own rules;
/// the time caps only bound a runaway.
MissionConfig mission_config() {
  MissionConfig c;
  c.global_options = {60.0, 30'000};
  c.simulation.local_time_budget_s = 60.0;
  c.simulation.global_fallback_options = {60.0, 30'000, {}, false};
  return c;
}

TEST(RandomWorlds, MissionsEndInADocumentedOutcomeWithAFlownVerdict) {
  int flown = 0, safe = 0, reached = 0, unavoidable = 0, no_reference = 0;
  std::map<std::string, int> outcomes;
  for (int i = 0; i < world_count; i += mission_every) {
    const RandomWorld& w = world(i);
    const MissionRun run = run_mission(w.scenario, mission_config());
    const std::string where = label(w);
    if (!run.global.found()) {
      ++no_reference;
      EXPECT_FALSE(run.global.reason.empty()) << where;
      EXPECT_FALSE(run.flight) << where << ": flew without a reference";
      continue;
    }
    ASSERT_TRUE(run.flight) << where << ": a reference was found but not flown";
    const SimulationResult& f = *run.flight;
    ++flown;
    ++outcomes[std::string(to_string(f.status))];
    EXPECT_TRUE(documented(f.status)) << where;
    EXPECT_TRUE(f.flown_verdict.validated) << where << ": the flown track has no verdict";
    EXPECT_GE(f.flown.size(), 2u) << where;
    if (f.status != MissionStatus::GoalReached) { EXPECT_FALSE(f.reason.empty()) << where; }
    // What happened on a flight that is not safe (few lines; the unavoidable ones are
    // expected, docs/robustness.md).
    if (!f.safe()) {
      std::printf("unsafe %s status %s reason %s\n", where.c_str(), std::string(to_string(f.status)).c_str(),
                  f.reason.c_str());
      for (const DetectionRecord& d : f.detections)
        std::printf("  detection %s %s %s t=%.1f at (%.0f %.0f %.0f) dist %.0f action %s unavoidable %d\n",
                    d.name.c_str(), d.kind.c_str(), d.detection.c_str(), d.time_s, d.position.x(), d.position.y(),
                    d.position.z(), d.distance_m, std::string(to_string(d.action)).c_str(),
                    int(d.no_reaction_distance));
      for (const Violation& v : f.flown_verdict.violations)
        std::printf("  flown %s amount %.2f at (%.0f %.0f %.0f)\n", std::string(to_string(v.kind)).c_str(), v.amount,
                    v.where.x(), v.where.y(), v.where.z());
    }
    safe += f.safe();
    reached += f.status == MissionStatus::GoalReached;
    unavoidable += f.had_unavoidable_event();
    // docs/safety.md: a flight on a feasible reference is safe, or an event left it no
    // reaction distance.
    if (run.global.feasible()) {
      EXPECT_TRUE(f.safe() || f.had_unavoidable_event())
          << where << ": unsafe flight, status " << to_string(f.status) << " (" << f.reason << "), "
          << f.flown_verdict.violations.size() << " flown violations"
          << (f.flown_verdict.violations.empty()
                  ? std::string()
                  : ", first " + std::string(to_string(f.flown_verdict.violations[0].kind)));
    }
    if (w.kind == WorldKind::WalledIn) { EXPECT_NE(f.status, MissionStatus::GoalReached) << where; }
  }
  std::string o;
  for (const auto& [status, count] : outcomes) o += " " + status + "=" + std::to_string(count);
  std::printf(
      "[ missions ] %d flown (%s ), %d safe, %d reached the goal, %d with an unavoidable event, %d without a "
      "reference\n",
      flown, o.c_str(), safe, reached, unavoidable, no_reference);
  RecordProperty("missions_flown", flown);
  RecordProperty("missions_safe", safe);
  EXPECT_GT(reached, 0);
}

/// The JSON without its wall-clock fields.
nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"wall_time_s", "latency_s", "latency_mean_s", "latency_max_s", "call_latency_max_s",
                            "decision_s", "decision_cpu_s", "decision_max_s", "late"})
      j.erase(key);
    for (auto& [k, v] : j.items()) v = without_timing(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = without_timing(v);
  }
  return j;
}

void expect_same_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << where << ", point " << k;
}

TEST(RandomWorlds, TheSameSeedGivesTheSameOutputs) {
  int compared = 0;
  for (int i = 0; i < world_count; i += determinism_every) {
    const RandomWorld& w1 = world(i);
    const RandomWorld w2 = make_world(i);
    ASSERT_EQ(w1.yaml, w2.yaml);
    for (const std::string& name : global_planner_names()) {
      MissionConfig c = mission_config();
      c.global_planner = name;
      // The property test's node budgets, with a time cap that never decides.
      c.global_options = {60.0, property_options(name).node_budget};
      const EquivalentDigitalMap m1 = planning_map(w1.scenario), m2 = planning_map(w2.scenario);
      const PlanResult a = plan_reference(w1.scenario, m1, c), b = plan_reference(w2.scenario, m2, c);
      const std::string where = label(w1) + ", " + name;
      ASSERT_NE(a.status, PlanStatus::TimeBudget) << where << ": the clock decided (the budget is a cap here)";
      expect_same_points(a.trajectory.points, b.trajectory.points, where);
      EXPECT_EQ(without_timing(to_json(a)), without_timing(to_json(b))) << where;
      ++compared;
    }
    const MissionRun r1 = run_mission(w1.scenario, mission_config()), r2 = run_mission(w2.scenario, mission_config());
    ASSERT_EQ(r1.flight.has_value(), r2.flight.has_value()) << label(w1);
    if (!r1.flight) continue;
    expect_same_points(r1.flight->flown.points, r2.flight->flown.points, label(w1) + ", flown track");
    expect_same_points(r1.flight->final_waypoints, r2.flight->final_waypoints, label(w1) + ", final waypoints");
    EXPECT_EQ(without_timing(simulation_summary_json(*r1.flight)), without_timing(simulation_summary_json(*r2.flight)))
        << label(w1);
    EXPECT_EQ(without_timing(simulation_events_json(*r1.flight)), without_timing(simulation_events_json(*r2.flight)))
        << label(w1);
    ++compared;
  }
  RecordProperty("determinism_comparisons", compared);
  EXPECT_GT(compared, 0);
}

}  // namespace
}  // namespace uavplan
