// The planning map bounds the analytic layers from above between its nodes (issue 28 class
// 3, issue 36 items 2-3). For random terrains and threats, the bilinear surface of the
// ground, threat and fused grids at random points strictly between nodes must be at or
// above eqs. 8-11 evaluated here with the test's own arithmetic, and above them by no more
// than the margin stated below; a map with a threat added in flight must equal, node for
// node, the map built with it.
//
// The margin. Within a cell C, a layer's node values are f(node) + R(node), where R(node) is
// the largest raise E(C') of a cell C' the node is a corner of, and each cell's raise is at
// most the sum over the layer's features k of min(kappa_k(C'), osc_k(C')): kappa the
// interpolation error bound h^2/8 (max|f_xx| + max|f_yy|), osc the feature's variation
// (max - min) over the cell; a convex part (eq. 8's cone where it is a pit) may take no
// raise, but then the interpolant lies above it by at most its variation. So at a point p of C
//   I(f + R)(p) - f(p) = (I f - f)(p) + I(R)(p) <= 2 sum_k min(kappa_k(B), osc_k(B)),
// B the 3 x 3 cells around C (the cells the corners of C are corners of). The test bounds
// kappa with simpler (looser) second-derivative bounds than the map's: a peak's |f_xx| <=
// 2|h|/x_s^2, a threat's <= alpha n c (4n + 2) / D_min^(n+1), eq. 8's from its coefficients
// (base_bound). Where two layers meet in a max (the
// ground's z1 against z2, the fused grid's ground against threats) the max of the raised
// node values can exceed both layers where they cross inside C: that adds at most the
// smaller of the two layers' largest lead over the other at C's corners, plus both margins.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

// ---- eqs. 8-11, the test's own ----

double eq8_m(const BaseTerrain& t, double unit_m, double x_m, double y_m) {
  const double x = x_m / unit_m, y = y_m / unit_m, r = std::sqrt(x * x + y * y);
  return t.scale_m * (std::sin(y + t.a) + t.b * std::sin(x) + t.c * std::cos(t.d * r) + t.e * std::cos(y) +
                      t.f * std::sin(t.g * r) + t.offset);
}
double peak_m(const Peak& p, double x_m, double y_m) {
  const double u = (x_m - p.x_m) / p.x_decay_m, v = (y_m - p.y_m) / p.y_decay_m;
  return p.height_m * std::exp(-u * u - v * v);
}
double threat_denominator(const Threat& t, double unit_m, double x_m, double y_m) {
  const double dx = (x_m - t.x_m) / unit_m, dy = (y_m - t.y_m) / unit_m;
  return t.b + t.c * dx * dx + t.d * dy * dy;
}
double threat_m(const Threat& t, double unit_m, double x_m, double y_m) {
  return t.alpha / std::pow(threat_denominator(t, unit_m, x_m, y_m), t.n);
}

struct Formula {
  const MapSpec& s;
  double z1(double x, double y) const {
    return s.base_terrain ? eq8_m(*s.base_terrain, s.horizontal_unit_m, x, y) : 0.0;
  }
  double z2(double x, double y) const {
    double z = 0.0;
    for (const Peak& p : s.peaks) z += peak_m(p, x, y);
    return z;
  }
  /// Eq. 12's ground: max(z1, z2); with no base terrain the map's floor is 0 (as
  /// AnalyticTerrain::height_m).
  double ground(double x, double y) const { return std::max(z1(x, y), z2(x, y)); }
  double threats(double x, double y) const {
    double f = 0.0;
    for (const Threat& t : s.threats) f += threat_m(t, s.horizontal_unit_m, x, y);
    return f;
  }
};

// ---- extremes of one feature over a box, the test's own ----

struct Box {
  double x0, x1, y0, y1;
};
double nearest_offset(double a, double b, double c) { return std::clamp(c, a, b) - c; }
double farthest_offset(double a, double b, double c) { return std::max(std::abs(a - c), std::abs(b - c)); }

/// min(kappa, osc) of a peak over a box.
double peak_bound(const Peak& p, const Box& b, double k) {
  const double nu = nearest_offset(b.x0, b.x1, p.x_m) / p.x_decay_m,
               nv = nearest_offset(b.y0, b.y1, p.y_m) / p.y_decay_m;
  const double fu = farthest_offset(b.x0, b.x1, p.x_m) / p.x_decay_m,
               fv = farthest_offset(b.y0, b.y1, p.y_m) / p.y_decay_m;
  const double osc = std::abs(p.height_m) * (std::exp(-nu * nu - nv * nv) - std::exp(-fu * fu - fv * fv));
  const double kappa =
      k * 2.0 * std::abs(p.height_m) * (1.0 / (p.x_decay_m * p.x_decay_m) + 1.0 / (p.y_decay_m * p.y_decay_m));
  return std::min(osc, kappa);
}

double threat_bound(const Threat& t, double unit_m, const Box& b, double k) {
  const double nx = nearest_offset(b.x0, b.x1, t.x_m) / unit_m, ny = nearest_offset(b.y0, b.y1, t.y_m) / unit_m;
  const double fx = farthest_offset(b.x0, b.x1, t.x_m) / unit_m, fy = farthest_offset(b.y0, b.y1, t.y_m) / unit_m;
  const double d_min = t.b + t.c * nx * nx + t.d * ny * ny, d_max = t.b + t.c * fx * fx + t.d * fy * fy;
  const double osc = t.alpha / std::pow(d_min, t.n) - t.alpha / std::pow(d_max, t.n);
  const double kappa =
      k * t.alpha * t.n * (4.0 * t.n + 2.0) * (t.c + t.d) / std::pow(d_min, t.n + 1.0) / (unit_m * unit_m);
  return std::min(osc, kappa);
}

/// Eq. 8's bound over a box: its smooth terms from the coefficients (sin(Y + a), b sin X,
/// e cos Y, c cos(d rho): 1, |b|, |e|, |c| d^2 on the axes they bend), and its last term,
/// f sin(g rho), a cone at the origin: split into the cone s |g| rho (s = scale f sign g),
/// bounded by its variation |s g| (rho_max - rho_min) over the box or by the whole term's
/// curvature |f| max(g^2, |g| / rho_min), and the rest, whose curvature is at most |f| g^2.
double base_bound(const BaseTerrain& t, double unit_m, const Box& b, double k) {
  const double per = k * std::abs(t.scale_m) / (unit_m * unit_m);
  const double g = std::abs(t.g);
  const double smooth =
      per * (std::abs(t.b) + 1.0 + std::abs(t.e) + 2.0 * std::abs(t.c) * t.d * t.d + 2.0 * std::abs(t.f) * g * g);
  const double xn = nearest_offset(b.x0, b.x1, 0.0) / unit_m, yn = nearest_offset(b.y0, b.y1, 0.0) / unit_m;
  const double xf = farthest_offset(b.x0, b.x1, 0.0) / unit_m, yf = farthest_offset(b.y0, b.y1, 0.0) / unit_m;
  const double rho_min = std::hypot(xn, yn), rho_max = std::hypot(xf, yf);
  const double variation = std::abs(t.scale_m * t.f) * g * (rho_max - rho_min);
  const double curvature = per * 2.0 * std::abs(t.f) * std::max(g * g, rho_min > 0.0 ? g / rho_min : 1e300);
  return smooth + std::min(variation, curvature);
}

// ---- random worlds ----

double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

/// A centre somewhere in the map: on a node, mid-cell, or anywhere.
double centre_in(std::mt19937_64& rng, double lo, double hi, double h) {
  const double x = std::uniform_real_distribution<double>(lo, hi)(rng);
  switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
    case 0: return lo + std::round((x - lo) / h) * h;
    case 1: return lo + (std::floor((x - lo) / h) + 0.5) * h;
    default: return x;
  }
}

MapSpec random_world(std::mt19937_64& rng, double h) {
  std::uniform_real_distribution<double> unit01(0.0, 1.0), sym(-1.0, 1.0);
  MapSpec s;
  const double w = h * std::uniform_int_distribution<int>(30, 70)(rng),
               d = h * std::uniform_int_distribution<int>(20, 50)(rng);
  // The origin of eq. 8 (its cone's tip) inside the map about half the time.
  const double x0 = unit01(rng) < 0.5 ? -unit01(rng) * w : unit01(rng) * w;
  const double y0 = unit01(rng) < 0.5 ? -unit01(rng) * d : unit01(rng) * d;
  s.bounds = {x0, x0 + w, y0, y0 + d};
  s.resolution_m = h;
  s.horizontal_unit_m = h * log_uniform(rng, 2.0, 30.0);
  if (unit01(rng) < 0.8) {
    BaseTerrain t;
    t.a = 3.0 * sym(rng), t.b = sym(rng), t.c = sym(rng), t.d = 3.0 * sym(rng);
    t.e = sym(rng), t.f = sym(rng), t.g = 3.0 * sym(rng);
    t.scale_m = (unit01(rng) < 0.2 ? -1.0 : 1.0) * log_uniform(rng, 1.0, 300.0);
    t.offset = 3.0 * sym(rng);
    s.base_terrain = t;
  }
  const int peaks = std::uniform_int_distribution<int>(0, 10)(rng);
  for (int k = 0; k < peaks; ++k) {
    Peak p;
    p.name = "peak " + std::to_string(k);
    p.x_m = centre_in(rng, s.bounds.x_min_m, s.bounds.x_max_m, h);
    p.y_m = centre_in(rng, s.bounds.y_min_m, s.bounds.y_max_m, h);
    p.height_m = (unit01(rng) < 0.25 ? -1.0 : 1.0) * log_uniform(rng, 5.0, 2500.0);
    p.x_decay_m = h * log_uniform(rng, 0.2, 50.0);
    p.y_decay_m = h * log_uniform(rng, 0.2, 50.0);
    s.peaks.push_back(p);
  }
  auto random_threat = [&](double peak_lo_m, double peak_hi_m) {
    Threat t;
    t.x_m = centre_in(rng, s.bounds.x_min_m, s.bounds.x_max_m, h);
    t.y_m = centre_in(rng, s.bounds.y_min_m, s.bounds.y_max_m, h);
    t.n = double(std::uniform_int_distribution<int>(1, 3)(rng));
    t.b = log_uniform(rng, 0.05, 3.0);
    // Widths (where the field has fallen by 2^n) from a fifth of a cell to 50 cells.
    const double wx = h * log_uniform(rng, 0.2, 50.0), wy = h * log_uniform(rng, 0.2, 50.0);
    t.c = t.b * std::pow(s.horizontal_unit_m / wx, 2);
    t.d = t.b * std::pow(s.horizontal_unit_m / wy, 2);
    t.alpha = log_uniform(rng, peak_lo_m, peak_hi_m) * std::pow(t.b, t.n);
    return t;
  };
  const int threats = std::uniform_int_distribution<int>(0, 6)(rng);
  for (int k = 0; k < threats; ++k) s.threats.push_back(random_threat(0.01, 3000.0));
  if (unit01(rng) < 0.4) {
    // Many small threats, each under 0.5 m at its peak, together well above it.
    const Threat seed = random_threat(0.01, 0.49);
    const int many = std::uniform_int_distribution<int>(50, 200)(rng);
    for (int k = 0; k < many; ++k) {
      Threat t = random_threat(0.05, 0.49);
      t.x_m = seed.x_m + 3.0 * h * sym(rng);
      t.y_m = seed.y_m + 3.0 * h * sym(rng);
      s.threats.push_back(t);
    }
  }
  for (std::size_t k = 0; k < s.threats.size(); ++k) s.threats[k].name = "threat " + std::to_string(k);
  return s;
}

// ---- the measurement ----

struct Worst {
  double below_m = -std::numeric_limits<double>::infinity();  ///< largest formula - map
  double ratio = 0.0;                                         ///< largest over-read / margin
  double above_m = 0.0;                                       ///< largest over-read
  std::string where;
  std::size_t points = 0;
};

struct Reading {
  double map_m, formula_m, margin_m;
  double least_m;  ///< the lowest the map may read: the formula, less what the threat tails leave out
};

void observe(Worst& w, const Reading& r, const std::string& where) {
  ++w.points;
  const double slack = 1e-9 * (1.0 + std::abs(r.formula_m));
  const double below = r.least_m - r.map_m - slack;
  if (below > w.below_m) {
    w.below_m = below;
    if (below > 0.0)
      w.where = where + ": map " + std::to_string(r.map_m) + " formula " + std::to_string(r.formula_m) + " least " +
                std::to_string(r.least_m);
  }
  const double above = r.map_m - r.formula_m;
  w.above_m = std::max(w.above_m, above);
  const double ratio = (above - slack) / r.margin_m;
  if (ratio > w.ratio) {
    w.ratio = ratio;
    if (ratio > 1.0) w.where = where + ": over by " + std::to_string(above) + " margin " + std::to_string(r.margin_m);
  }
}

/// Every grid of the map at `samples` random points strictly between nodes, half of them
/// within two cells of a feature's centre (where sub-cell features and crests are).
void measure(const MapSpec& s, const EquivalentDigitalMap& map, std::mt19937_64& rng, std::size_t samples,
             Worst& ground, Worst& threat, Worst& fused) {
  const Formula f{s};
  const HeightGrid& g = map.ground_grid();
  const double h = g.spacing_m(), k = h * h / 8.0, u = s.horizontal_unit_m;
  std::uniform_real_distribution<double> frac(1e-3, 1.0 - 1e-3), sym(-2.0, 2.0);
  std::vector<Vec2> centres;
  for (const Peak& p : s.peaks) centres.emplace_back(p.x_m, p.y_m);
  for (const Threat& t : s.threats) centres.emplace_back(t.x_m, t.y_m);
  if (s.base_terrain) centres.emplace_back(0.0, 0.0);
  const double tail = map.threat_tail_bound_m();
  for (std::size_t n = 0; n < samples; ++n) {
    double cx, cy;
    if (!centres.empty() && n % 2 == 0) {
      const Vec2 c = centres[std::uniform_int_distribution<std::size_t>(0, centres.size() - 1)(rng)];
      cx = (c.x() - g.bounds().x_min_m) / h + sym(rng);
      cy = (c.y() - g.bounds().y_min_m) / h + sym(rng);
    } else {
      cx = std::uniform_real_distribution<double>(0.0, double(g.columns() - 1))(rng);
      cy = std::uniform_real_distribution<double>(0.0, double(g.rows() - 1))(rng);
    }
    const double ci = std::clamp(std::floor(cx), 0.0, double(g.columns() - 2));
    const double cj = std::clamp(std::floor(cy), 0.0, double(g.rows() - 2));
    const double x = g.node_x_m(std::size_t(ci)) + frac(rng) * h, y = g.node_y_m(std::size_t(cj)) + frac(rng) * h;
    const double xa = g.node_x_m(std::size_t(ci)), ya = g.node_y_m(std::size_t(cj));
    const Box cell_block{xa - h, xa + 2.0 * h, ya - h, ya + 2.0 * h};
    const std::array<Vec2, 4> corners{Vec2(xa, ya), Vec2(xa + h, ya), Vec2(xa, ya + h), Vec2(xa + h, ya + h)};
    auto crossing = [&](auto&& a, auto&& b) {
      double a_lead = 0.0, b_lead = 0.0;
      for (const Vec2& c : corners) {
        a_lead = std::max(a_lead, a(c.x(), c.y()) - b(c.x(), c.y()));
        b_lead = std::max(b_lead, b(c.x(), c.y()) - a(c.x(), c.y()));
      }
      return std::min(a_lead, b_lead);
    };

    double m_peaks = 0.0, m_threats = 0.0;
    for (const Peak& p : s.peaks) m_peaks += 2.0 * peak_bound(p, cell_block, k);
    for (const Threat& t : s.threats) m_threats += 2.0 * threat_bound(t, u, cell_block, k);
    const double m_base = s.base_terrain ? 2.0 * base_bound(*s.base_terrain, u, cell_block, k) : 0.0;
    const auto z1 = [&](double a, double b) { return f.z1(a, b); };
    const auto z2 = [&](double a, double b) { return f.z2(a, b); };
    const auto gr = [&](double a, double b) { return f.ground(a, b); };
    const auto th = [&](double a, double b) { return f.threats(a, b); };
    const double m_ground = m_base + m_peaks + crossing(z1, z2);
    const double m_fused = m_ground + m_threats + crossing(gr, th);

    char where[160];
    std::snprintf(where, sizeof where, "(%.3f, %.3f), cell %g %g", x, y, ci, cj);
    const double t_formula = f.threats(x, y), g_formula = f.ground(x, y);
    // A margin of 0 (a flat layer) still allows the rounding slack.
    const double tiny = 1e-12;
    observe(ground, {g.bilinear(x, y), g_formula, m_ground + tiny, g_formula}, where);
    observe(threat, {map.threat_grid_everywhere().bilinear(x, y), t_formula, m_threats + tiny, t_formula - tail},
            where);
    // Where the sum is under the tails' allowance (or there is none) some corner may be
    // outside every threat's box, and a node no threat reached holds the ground, which can
    // be below the datum (eq. 12's max with a 0 or tiny field is not taken there).
    const double fused_least =
        !s.threats.empty() && t_formula >= tail ? std::max(g_formula, t_formula - tail) : g_formula;
    observe(fused,
            {map.fused_grid_everywhere().bilinear(x, y), std::max(g_formula, t_formula), m_fused + tiny, fused_least},
            where);
  }
}

void report(const char* what, const Worst& w) {
  std::printf(
      "%-7s %zu points: worst under-read %.3g m (beyond the allowance), worst over-read %.4g m, "
      "%.3f of its margin\n",
      what, w.points, w.below_m, w.above_m, w.ratio);
  EXPECT_LE(w.below_m, 0.0) << what << " reads below the formula at " << w.where;
  EXPECT_LE(w.ratio, 1.0) << what << " reads above the formula by more than the margin at " << w.where;
}

TEST(ConservativeMap, BetweenNodesTheMapIsAtOrAboveEqs8To11AndWithinTheMargin) {
  std::mt19937_64 rng(20261218);
  Worst ground, threat, fused;
  for (const double h : {10.0, 100.0, 250.0}) {
    for (int world = 0; world < 24; ++world) {
      const MapSpec s = random_world(rng, h);
      SCOPED_TRACE("spacing " + std::to_string(h) + " world " + std::to_string(world));
      const EquivalentDigitalMap map(s);
      measure(s, map, rng, 1500, ground, threat, fused);
    }
  }
  report("ground", ground);
  report("threat", threat);
  report("fused", fused);
}

TEST(ConservativeMap, SubCellFeaturesAndCrestsBetweenNodesAreHeld) {
  // The findings' shapes: a threat narrower than a cell (F3a), a peak of 25 m decay (F3b),
  // both mid-cell on a 100 m grid, and a ridge 4.6 cells wide whose crest lies between
  // nodes (M2): the map's highest node is the formula's peak, where sampling read 578 m
  // for M2's 600 m and next to nothing for the others.
  MapSpec s;
  s.bounds = {0.0, 4000.0, 0.0, 3000.0};
  s.resolution_m = 100.0;
  s.peaks = {{"needle", 1250, 1550, 1500, 25, 25}};
  s.threats = {{"spike", 2750, 1550, 2000, 1, 2000, 2000, 1}, {"ridge", 1050, 500, 0.6, 0.1, 0.5, 0.0001, 3}};
  const EquivalentDigitalMap map(s);
  EXPECT_GE(map.ground_grid().bilinear(1250, 1550), 1500.0);
  EXPECT_GE(map.threat_grid_everywhere().bilinear(2750, 1550), 2000.0 - map.threat_tail_bound_m());
  // The ridge's crest (x = 1050, between the nodes at 1000 and 1100): 600 m at y = 500.
  const double crest = s.threats[1].height_m(1050, 500, 1000.0);
  EXPECT_NEAR(crest, 600.0, 1e-9);
  EXPECT_GE(map.threat_grid_everywhere().bilinear(1050, 500), crest);
  // And not far above it: a node beside the crest is raised by the cell's own bound
  // (22 m from 578), not by its steep neighbour's.
  EXPECT_LT(map.threat_grid_everywhere().bilinear(1050, 500), crest + 25.0);
}

TEST(ConservativeMap, AThreatAddedInFlightGivesTheNodesOfTheMapBuiltWithIt) {
  std::mt19937_64 rng(36);
  int compared = 0;
  for (int world = 0; world < 12; ++world) {
    MapSpec s = random_world(rng, world % 2 == 0 ? 100.0 : 25.0);
    if (s.threats.size() < 2) continue;
    ++compared;
    // The last third of the threats pop up in flight, one at a time.
    const std::size_t known = s.threats.size() - std::max<std::size_t>(1, s.threats.size() / 3);
    MapSpec before = s;
    before.threats.resize(known);
    EquivalentDigitalMap in_flight(before, 30.0);
    for (std::size_t k = known; k < s.threats.size(); ++k) in_flight.add_threat(s.threats[k]);
    const EquivalentDigitalMap built(s, 30.0);
    const std::vector<Threat> more(s.threats.begin() + std::ptrdiff_t(known), s.threats.end());
    const EquivalentDigitalMap judged = EquivalentDigitalMap(before, 10.0).with_lateral_margin(30.0, more);
    std::size_t differing = 0;
    for (std::size_t j = 0; j < built.fused_grid_everywhere().rows(); ++j) {
      for (std::size_t i = 0; i < built.fused_grid_everywhere().columns(); ++i) {
        for (const EquivalentDigitalMap* m : {&std::as_const(in_flight), &judged}) {
          differing += m->threat_grid_everywhere().at(i, j) != built.threat_grid_everywhere().at(i, j) ||
                       m->fused_grid_everywhere().at(i, j) != built.fused_grid_everywhere().at(i, j) ||
                       m->floor_grid().at(i, j) != built.floor_grid().at(i, j);
        }
      }
    }
    EXPECT_EQ(differing, 0u) << "world " << world;
  }
  EXPECT_GE(compared, 5);  // the property was exercised
}

TEST(ConservativeMap, ThePaperMountainReadsAboutAMetreAboveTheFormula) {
  // How far above eqs. 8-9 the paper mountain's ground reads between nodes, and its threat
  // field above eqs. 10-11 (docs/architecture.md quotes these; rerun with
  // build/release/tests/map/uavplan_map_tests --gtest_filter='ConservativeMap.ThePaper*').
  // Apart: the cells where z1 and z2 cross (eq. 12's max taken at the nodes lies above both
  // layers along the crease, as it did before the layers were bounded).
  const Scenario sc = load_scenario_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-mountain.yaml");
  const EquivalentDigitalMap map(sc.map);
  const Formula f{sc.map};
  const HeightGrid& g = map.ground_grid();
  struct Stat {
    double max = 0.0, sum = 0.0;
    std::size_t n = 0;
    void add(double v) { max = std::max(max, v), sum += v, ++n; }
    double mean() const { return sum / double(n); }
  } ground, crease, threat, nodes;
  double below = -1e300;
  // Nine points inside each cell (at quarter offsets) and every node.
  for (std::size_t j = 0; j + 1 < g.rows(); ++j) {
    for (std::size_t i = 0; i + 1 < g.columns(); ++i) {
      const double x0 = g.node_x_m(i), y0 = g.node_y_m(j), h = g.spacing_m();
      nodes.add(g.at(i, j) - f.ground(x0, y0));
      int sides = 0;
      for (const double a : {0.0, 1.0})
        for (const double b : {0.0, 1.0}) sides |= f.z1(x0 + a * h, y0 + b * h) > f.z2(x0 + a * h, y0 + b * h) ? 1 : 2;
      for (const double a : {0.25, 0.5, 0.75}) {
        for (const double b : {0.25, 0.5, 0.75}) {
          const double x = x0 + a * h, y = y0 + b * h;
          const double dg = g.bilinear(x, y) - f.ground(x, y);
          const double dt = map.threat_grid_everywhere().bilinear(x, y) - f.threats(x, y);
          (sides == 3 ? crease : ground).add(dg);
          threat.add(dt);
          below = std::max({below, -dg, -dt - map.threat_tail_bound_m()});
        }
      }
    }
  }
  std::printf(
      "paper mountain, %zu points between nodes: the ground above eqs. 8-9 by at most %.3f m (mean %.3f m), "
      "%.3f m (mean %.3f m) in the %zu points of cells where z1 and z2 cross; at the nodes at most %.3f m "
      "(mean %.3f m); the threat field above eqs. 10-11 by at most %.3f m (mean %.4f m); lowest reading "
      "%.2e m under (threats' tails: %.1e m)\n",
      ground.n + crease.n, ground.max, ground.mean(), crease.max, crease.mean(), crease.n, nodes.max, nodes.mean(),
      threat.max, threat.mean(), below, map.threat_tail_bound_m());
  EXPECT_LE(below, 1e-9);
  // The raise is the interpolation error bound where the ground is smooth: under a metre
  // at the peaks' tops (h^2/8 * 2 * 2300 m * (1/5 km^2 + 1/3.5 km^2) = 0.7 m for P2).
  EXPECT_LT(ground.max, 1.5);
  EXPECT_LT(ground.mean(), 0.5);
}

// ---- the low envelope (issue 29) ----
//
// The map's low ground (what above-ground ceilings are measured from) must be at or below
// eqs. 8-9 everywhere between nodes. Its margin: each layer k is lowered at a node by R_k,
// the largest cell bound of the cells the node is a corner of, at most half the test's m_k
// over those cells (m doubles the bound for the interpolation error); the node takes
// max(L1, L2) less D, the largest over those cells of d(C') = the smaller of L1's and L2's
// largest leads over each other at C''s corners. At a point p of C, with the nodes'
// L_k >= z_k - m_k / 2:
//   ground(p) - I(low)(p) <= (ground - I ground)(p) + max_k R_k + D
//                          <= (m_1 + m_2) / 2 + (m_1 + m_2) / 2 + D,
// since ground - I(ground) <= max_k (z_k - I z_k) (I(max) >= max(I)). D is bounded from
// the formula at the nodes of the 5 x 5 cells round C: L1 - L2 <= z1 - z2 + m_2 / 2.

void measure_low(const MapSpec& s, const EquivalentDigitalMap& map, std::mt19937_64& rng, std::size_t samples,
                 Worst& low) {
  const Formula f{s};
  const HeightGrid& g = map.low_ground_grid();
  const double h = g.spacing_m(), k = h * h / 8.0, u = s.horizontal_unit_m;
  std::uniform_real_distribution<double> frac(1e-3, 1.0 - 1e-3), sym(-2.0, 2.0);
  std::vector<Vec2> centres;
  for (const Peak& p : s.peaks) centres.emplace_back(p.x_m, p.y_m);
  if (s.base_terrain) centres.emplace_back(0.0, 0.0);
  const auto bounds_over = [&](const Box& b, double& m_base, double& m_peaks) {
    m_peaks = 0.0;
    for (const Peak& p : s.peaks) m_peaks += 2.0 * peak_bound(p, b, k);
    m_base = s.base_terrain ? 2.0 * base_bound(*s.base_terrain, u, b, k) : 0.0;
  };
  for (std::size_t n = 0; n < samples; ++n) {
    double cx, cy;
    if (!centres.empty() && n % 2 == 0) {
      const Vec2 c = centres[std::uniform_int_distribution<std::size_t>(0, centres.size() - 1)(rng)];
      cx = (c.x() - g.bounds().x_min_m) / h + sym(rng);
      cy = (c.y() - g.bounds().y_min_m) / h + sym(rng);
    } else {
      cx = std::uniform_real_distribution<double>(0.0, double(g.columns() - 1))(rng);
      cy = std::uniform_real_distribution<double>(0.0, double(g.rows() - 1))(rng);
    }
    const double ci = std::clamp(std::floor(cx), 0.0, double(g.columns() - 2));
    const double cj = std::clamp(std::floor(cy), 0.0, double(g.rows() - 2));
    const double xa = g.node_x_m(std::size_t(ci)), ya = g.node_y_m(std::size_t(cj));
    const double x = xa + frac(rng) * h, y = ya + frac(rng) * h;
    double m_base = 0.0, m_peaks = 0.0, m5_base = 0.0, m5_peaks = 0.0;
    bounds_over(Box{xa - h, xa + 2.0 * h, ya - h, ya + 2.0 * h}, m_base, m_peaks);
    bounds_over(Box{xa - 2.0 * h, xa + 3.0 * h, ya - 2.0 * h, ya + 3.0 * h}, m5_base, m5_peaks);
    // D: over the 9 cells whose corners C's corners are (their corners are the 16 nodes
    // from xa - h to xa + 2h).
    double d_bound = 0.0;
    for (int a = -1; a <= 1; ++a) {
      for (int b = -1; b <= 1; ++b) {
        double one = 0.0, two = 0.0;
        for (int da = 0; da <= 1; ++da) {
          for (int db = 0; db <= 1; ++db) {
            const double X = xa + (a + da) * h, Y = ya + (b + db) * h;
            const double lead = f.z1(X, Y) - f.z2(X, Y);
            one = std::max(one, lead + 0.5 * m5_peaks);
            two = std::max(two, -lead + 0.5 * m5_base);
          }
        }
        d_bound = std::max(d_bound, std::min(one, two));
      }
    }
    const double margin = m_base + m_peaks + d_bound;
    char where[160];
    std::snprintf(where, sizeof where, "(%.3f, %.3f), cell %g %g", x, y, ci, cj);
    const double formula = f.ground(x, y);
    // Mirrored: the "map" is minus the low ground, the "formula" minus eqs. 8-9, so that
    // observe's under-read is the low ground reading above the formula.
    observe(low, {-g.bilinear(x, y), -formula, margin + 1e-12, -formula}, where);
  }
}

TEST(ConservativeMap, BetweenNodesTheLowGroundIsAtOrBelowEqs8To9AndWithinTheMargin) {
  std::mt19937_64 rng(20260429);
  Worst low;
  int shared = 0;
  for (const double h : {10.0, 100.0, 250.0}) {
    for (int world = 0; world < 24; ++world) {
      MapSpec s = random_world(rng, h);
      s.threats.clear();  // the ground alone
      SCOPED_TRACE("spacing " + std::to_string(h) + " world " + std::to_string(world));
      const EquivalentDigitalMap map(s);
      shared += &map.low_ground_grid() == &map.ground_grid();
      measure_low(s, map, rng, 1500, low);
    }
  }
  std::printf(
      "low ground: %zu points, worst reading above eqs. 8-9 %.3g m, worst under-read %.4g m, %.3f of its "
      "margin\n",
      low.points, low.below_m, low.above_m, low.ratio);
  EXPECT_LE(low.below_m, 0.0) << "the low ground reads above the formula at " << low.where;
  EXPECT_LE(low.ratio, 1.0) << "the low ground reads below the formula by more than the margin at " << low.where;
  EXPECT_LT(shared, 3 * 24) << "the worlds had relief";
}

TEST(ConservativeMap, FlatGroundHoldsOneGridForBothEnvelopes) {
  MapSpec s;
  s.bounds = {0.0, 3000.0, 0.0, 2000.0};
  s.resolution_m = 50.0;
  const EquivalentDigitalMap flat(s);
  EXPECT_EQ(&flat.low_ground_grid(), &flat.ground_grid()) << "a second grid of zeros";
  s.peaks = {{"hill", 1500, 1000, 300, 400, 400}};
  const EquivalentDigitalMap hill(s);
  EXPECT_NE(&hill.low_ground_grid(), &hill.ground_grid());
  // The copies of a map share both envelopes.
  const EquivalentDigitalMap judged = hill.with_lateral_margin(5.0);
  EXPECT_EQ(&judged.low_ground_grid(), &hill.low_ground_grid());
  EXPECT_EQ(&judged.ground_grid(), &hill.ground_grid());
  // At the top of the hill the low ground is below it by the interpolation error bound of
  // the cells round the top: h^2/8 (|f_xx| + |f_yy|) <= 50^2/8 * 2 * (2 * 300 / 400^2) =
  // 2.34 m (the bound is two-sided, though bilinear blends of a concave top are below it
  // anyway).
  EXPECT_LE(hill.low_ground_height_m(1500, 1000), 300.0);
  EXPECT_GT(hill.low_ground_height_m(1500, 1000), 300.0 - 2.35);
}

TEST(ConservativeMap, ThePaperMountainsLowGroundReadsAboutAMetreBelowTheFormula) {
  // How far below eqs. 8-9 the paper mountain's low ground reads between nodes (quoted in
  // docs/real-terrain.md, "Two envelopes of the ground"), apart from the cells where z1
  // and z2 cross near it, where a cell takes the lower layer.
  const Scenario sc = load_scenario_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-mountain.yaml");
  const EquivalentDigitalMap map(sc.map);
  const Formula f{sc.map};
  const HeightGrid& g = map.low_ground_grid();
  double worst = 0.0, sum = 0.0, crease_worst = 0.0, above = -1e300;
  std::size_t n = 0, crease_n = 0;
  for (std::size_t j = 2; j + 3 < g.rows(); ++j) {
    for (std::size_t i = 2; i + 3 < g.columns(); ++i) {
      const double x0 = g.node_x_m(i), y0 = g.node_y_m(j), h = g.spacing_m();
      // The layers' order at the 6 x 6 nodes round the cell: where it changes, a node of the
      // cell may be lowered by their lead (LowLayerMerge).
      int sides = 0;
      for (int a = -2; a <= 3; ++a)
        for (int b = -2; b <= 3; ++b) sides |= f.z1(x0 + a * h, y0 + b * h) > f.z2(x0 + a * h, y0 + b * h) ? 1 : 2;
      for (const double a : {0.25, 0.5, 0.75}) {
        for (const double b : {0.25, 0.5, 0.75}) {
          const double x = x0 + a * h, y = y0 + b * h;
          const double under = f.ground(x, y) - g.bilinear(x, y);
          above = std::max(above, -under);
          if (sides == 3) {
            crease_worst = std::max(crease_worst, under);
            ++crease_n;
          } else {
            worst = std::max(worst, under);
            sum += under;
            ++n;
          }
        }
      }
    }
  }
  std::printf(
      "paper mountain, low ground: below eqs. 8-9 by at most %.3f m (mean %.3f m) over %zu points, %.2f m in "
      "the %zu points of cells next to where z1 and z2 cross; highest reading %.2e m above\n",
      worst, sum / double(n), n, crease_worst, crease_n, above);
  EXPECT_LE(above, 1e-9);
  EXPECT_LT(worst, 2.0);
  EXPECT_LT(sum / double(n), 0.5);
}

}  // namespace
}  // namespace uavplan
