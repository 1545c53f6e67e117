// SPEC §4.1 "exact, not sampled": the exact checks against brute-force sampling at 1 cm
// on random pieces. A brute-force sample that finds more than the exact check is a miss,
// and there must be none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/grid_dilation.hpp"
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/polygon.hpp"
#include "uavplan/map/shape_intervals.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {
namespace {

constexpr double sample_m = 0.01;

/// A rough random height field: 2 m cells, heights 0-50 m, so that a 10 m segment
/// crosses several cells whose patches bend every which way.
HeightGrid rough_grid(std::mt19937_64& rng) {
  HeightGrid g(MapBounds{0.0, 80.0, 0.0, 80.0}, 2.0);
  std::uniform_real_distribution<double> h(0.0, 50.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = h(rng);
  return g;
}

/// Largest height step between neighbouring nodes over grid spacing: a slope bound.
double slope_bound(const HeightGrid& g) {
  double m = 0.0;
  for (std::size_t j = 0; j + 1 < g.rows(); ++j)
    for (std::size_t i = 0; i + 1 < g.columns(); ++i) {
      m = std::max({m, std::abs(g.at(i + 1, j) - g.at(i, j)), std::abs(g.at(i, j + 1) - g.at(i, j)),
                    std::abs(g.at(i + 1, j + 1) - g.at(i, j))});
    }
  return 2.0 * m / g.spacing_m();
}

double brute_max(const HeightGrid& g, const PathPiece& p) {
  const double len = std::max(p.horizontal_length_m, 1e-9);
  const auto n = static_cast<std::size_t>(std::ceil(len / sample_m));
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k <= n; ++k) {
    const double u = double(k) / double(n);
    const Vec3 q = p.at(u);
    best = std::max(best, g.bilinear(q.x(), q.y()) - q.z());
  }
  return best;
}

/// Own arithmetic: 0 inside the ring, else the distance to its nearest edge.
double own_distance_to_polygon(const Vec2& q, const std::vector<Vec2>& ring) {
  double d = point_in_polygon(q, ring) ? 0.0 : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 e = ring[i] - ring[j];
    const double s = std::clamp((q - ring[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    d = std::min(d, (q - (ring[j] + s * e)).norm());
  }
  return d;
}

TEST(ExactChecks, LineMaximumNeverMissesWhatOneCentimetreSamplingFinds) {
  std::mt19937_64 rng(7);
  const HeightGrid g = rough_grid(rng);
  const double slope = slope_bound(g);
  std::uniform_real_distribution<double> pos(5.0, 75.0), len(0.0, 10.0), ang(0.0, 2.0 * std::numbers::pi), z(0.0, 60.0);
  PieceQuery precise;
  precise.precise = true;
  int misses = 0;
  double worst_gap = 0.0;
  constexpr int trials = 100000;
  for (int t = 0; t < trials; ++t) {
    const Vec3 a(pos(rng), pos(rng), z(rng));
    const double l = len(rng), th = ang(rng);
    const Vec3 b(a.x() + l * std::cos(th), a.y() + l * std::sin(th), z(rng));
    const PathPiece p = PathPiece::line(a, b, 0);
    const double exact = g.max_on_piece(p, 1.0, -1.0, precise).value;
    const double brute = brute_max(g, p);
    if (brute > exact + 1e-9) ++misses;
    // Between samples the function rises at most its slope times half a step.
    const double dz = l > 0 ? std::abs(b.z() - a.z()) / l : 0.0;
    worst_gap = std::max(worst_gap, (exact - brute) / ((slope + dz) * sample_m / 2 + 1e-9));
  }
  EXPECT_EQ(misses, 0);
  EXPECT_LE(worst_gap, 1.0) << "the exact maximum exceeded what sampling allows for";
}

TEST(ExactChecks, ArcBoundNeverMissesAndIsWithinItsTolerance) {
  std::mt19937_64 rng(11);
  const HeightGrid g = rough_grid(rng);
  const double slope = slope_bound(g);
  std::uniform_real_distribution<double> pos(25.0, 55.0), radius(3.0, 20.0), ang(-std::numbers::pi, std::numbers::pi),
      z(0.0, 60.0);
  PieceQuery precise;
  precise.precise = true;
  int misses = 0, loose = 0;
  constexpr int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    PathPiece p;
    p.shape = PathPiece::Shape::Arc;
    p.centre = Vec2(pos(rng), pos(rng));
    p.radius_m = radius(rng);
    p.start_angle_rad = ang(rng);
    p.sweep_rad = ang(rng);
    p.horizontal_length_m = p.radius_m * std::abs(p.sweep_rad);
    const double z0 = z(rng), z1 = z(rng);
    p.z = {z0, z1 - z0, 0.0};
    const double exact = g.max_on_piece(p, 1.0, -1.0, precise).value;
    const double brute = brute_max(g, p);
    if (brute > exact + 1e-9) ++misses;
    const double dz = std::abs(z1 - z0) / std::max(p.horizontal_length_m, 1e-9);
    if (exact - brute > PieceQuery::arc_tolerance_m + (slope + dz) * sample_m / 2 + 1e-9) ++loose;
  }
  EXPECT_EQ(misses, 0);
  EXPECT_EQ(loose, 0);
}

TEST(ExactChecks, BufferedPolygonIntervalsHoldEverySampleInside) {
  std::mt19937_64 rng(3);
  // An L-shaped (non-convex) footprint.
  const std::vector<Vec2> ring{{20, 20}, {60, 20}, {60, 35}, {35, 35}, {35, 60}, {20, 60}};
  std::uniform_real_distribution<double> pos(0.0, 80.0), margin(0.0, 8.0), radius(3.0, 30.0),
      ang(-std::numbers::pi, std::numbers::pi);
  int misses = 0, extra = 0;
  // Fewer pieces in the slow builds (sanitizers, Debug), where this loop takes 16x longer.
  constexpr int trials = UAVPLAN_TEST_TIME_SCALE > 1 ? 1500 : 6000;
  for (int t = 0; t < trials; ++t) {
    PathPiece p;
    if (t % 2 == 0) {
      p = PathPiece::line(Vec3(pos(rng), pos(rng), 0), Vec3(pos(rng), pos(rng), 0), 0);
    } else {
      p.shape = PathPiece::Shape::Arc;
      p.centre = Vec2(pos(rng), pos(rng));
      p.radius_m = radius(rng);
      p.start_angle_rad = ang(rng);
      p.sweep_rad = ang(rng);
      p.horizontal_length_m = p.radius_m * std::abs(p.sweep_rad);
    }
    const double m = margin(rng);
    PieceIntervals near;
    intervals_near_polygon(p, ring, m, near);
    const auto n = static_cast<std::size_t>(std::ceil(std::max(p.horizontal_length_m, 1e-9) / sample_m));
    for (std::size_t k = 0; k <= n; ++k) {
      const double u = double(k) / double(n);
      // Own arithmetic: inside the ring, or within m of one of its edges.
      const double d = own_distance_to_polygon(p.horizontal_at(u), ring);
      bool in = false;
      for (const auto& [u0, u1] : near) in = in || (u >= u0 - 1e-12 && u <= u1 + 1e-12);
      if (d < m - 1e-9 && !in) ++misses;
      if (d > m + 1e-6 && in) ++extra;
    }
  }
  EXPECT_EQ(misses, 0);
  EXPECT_EQ(extra, 0);
}

// line_near_polygon answers only whether a segment meets the grown footprint (the
// decision the search's segment check needs by a tower). Measured here by sampling the
// segment every centimetre with its own distance arithmetic: a sample within the margin
// means it must say yes; the samples' least distance more than half a step beyond the
// margin (distance is 1-Lipschitz along the segment) means it must say no. Segments are
// drawn about the L-shaped footprint, many of them grazing it.
TEST(ExactChecks, ALineNearAPolygonIsFoundWhereverASampleIsWithinTheMargin) {
  std::mt19937_64 rng(41);
  const std::vector<Vec2> ring{{20, 20}, {60, 20}, {60, 35}, {35, 35}, {35, 60}, {20, 60}};
  std::uniform_real_distribution<double> pos(0.0, 80.0), margin(0.5, 8.0), unit(0.0, 1.0);
  auto own_distance = [&](const Vec2& q) { return own_distance_to_polygon(q, ring); };
  constexpr int trials = UAVPLAN_TEST_TIME_SCALE > 1 ? 1000 : 4000;
  int near_seen = 0, apart_seen = 0, disagree_with_intervals = 0;
  for (int t = 0; t < trials; ++t) {
    const double m = margin(rng);
    Vec2 p(pos(rng), pos(rng)), q(pos(rng), pos(rng));
    if (t % 2 == 1) {
      // A short segment whose nearest approach to a vertex or an edge is about the margin.
      const std::size_t k = std::size_t(unit(rng) * double(ring.size())) % ring.size();
      const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
      const Vec2 at = a + unit(rng) * (b - a);
      const Vec2 out = Vec2(b.y() - a.y(), a.x() - b.x()).normalized();
      const Vec2 along = (b - a).normalized();
      const Vec2 centre = at + (m + 0.4 * (unit(rng) - 0.5)) * (unit(rng) < 0.5 ? out : Vec2(-out));
      p = centre - 5.0 * along, q = centre + 5.0 * along;
    }
    const double length = (q - p).norm();
    const auto n = static_cast<std::size_t>(std::ceil(std::max(length, 1e-9) / sample_m));
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k <= n; ++k) least = std::min(least, own_distance(p + (double(k) / double(n)) * (q - p)));
    const bool found = line_near_polygon(p, q, ring, m);
    if (least <= m) {
      ++near_seen;
      EXPECT_TRUE(found) << "trial " << t << ": a sample " << least << " m from the footprint, margin " << m;
    } else if (least - 0.5 * length / double(n) > m + 1e-9) {
      ++apart_seen;
      EXPECT_FALSE(found) << "trial " << t << ": every sample beyond the margin, by " << least - m << " m";
    }
    // Away from a graze, the answer is whether intervals_near_polygon holds a stretch.
    if (std::abs(least - m) > 1e-3) {
      PieceIntervals near;
      intervals_near_polygon(PathPiece::line(Vec3(p.x(), p.y(), 0), Vec3(q.x(), q.y(), 0), 0), ring, m, near);
      disagree_with_intervals += int(found == near.empty());
    }
  }
  EXPECT_GT(near_seen, trials / 5);
  EXPECT_GT(apart_seen, trials / 5);
  EXPECT_EQ(disagree_with_intervals, 0);
}

// Collinear and degenerate cases, each with its true distance from own arithmetic: a
// ring closed by repeating its first vertex (as scenario files may write it), a segment
// along the extension of an edge, a segment across a U-shaped footprint's notch, a
// zero-length segment on an edge's line, and a segment along an edge itself.
TEST(ExactChecks, ALineNearAPolygonIsNotFooledByCollinearOrRepeatedPoints) {
  const std::vector<Vec2> closed_square{{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}};
  const std::vector<Vec2> u_shape{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};
  struct Case {
    const std::vector<Vec2>* ring;
    Vec2 p, q;
    double margin;
  };
  const std::vector<Case> cases{
      {&closed_square, {15, -3}, {20, -4}, 5.0},  // 5.83 m from the corner (10, 0)
      {&closed_square, {15, 0}, {20, 0}, 4.0},    // on the bottom edge's line, 5 m beyond its end
      {&closed_square, {15, 0}, {20, 0}, 6.0},    // the same, within the margin
      {&u_shape, {12, 20}, {18, 20}, 1.0},        // across the notch, 2 m from both arms
      {&u_shape, {12, 20}, {18, 20}, 2.5},
      {&closed_square, {0, -7}, {0, -7}, 5.0},  // a point on the left edge's line, 7 m below
      {&closed_square, {0, -7}, {0, -7}, 7.5},
      {&closed_square, {2, 0}, {8, 0}, 0.5},  // along an edge
  };
  for (const Case& c : cases) {
    double least = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 10000; ++k)
      least = std::min(least, own_distance_to_polygon(c.p + (k / 10000.0) * (c.q - c.p), *c.ring));
    EXPECT_EQ(line_near_polygon(c.p, c.q, *c.ring, c.margin), least <= c.margin)
        << "segment (" << c.p.transpose() << ") - (" << c.q.transpose() << "), margin " << c.margin << ", distance "
        << least;
  }
}

TEST(ExactChecks, ValidatorSegmentCheckNeverMissesASampledViolation) {
  // The whole validator on a map with rough terrain, a building and a zone: whenever
  // point_ok fails at some 1 cm sample of a segment, segment_ok must fail too.
  std::mt19937_64 rng(5);
  MapSpec spec;
  spec.bounds = {0, 200, 0, 200};
  spec.resolution_m = 10;
  spec.peaks = {{"a", 60, 60, 80, 15, 20}, {"b", 140, 120, 70, 20, 10}};
  spec.buildings = {{"block", {{90, 30}, {120, 30}, {120, 80}, {90, 80}}, 90.0}};
  NoFlyZone zone;
  zone.name = "zone";
  zone.shape = NoFlyZone::Shape::Circle;
  zone.centre = {60, 150};
  zone.radius_m = 25;
  zone.floor_m = 60;
  zone.ceiling_m = 120;
  spec.no_fly_zones = {zone};
  VehicleLimits v;
  v.min_clearance_m = 10;
  v.min_lateral_clearance_m = 5;
  v.tracking_tolerance_m = 1;
  v.ceiling = {Ceiling::Reference::AboveDatum, 150};
  const EquivalentDigitalMap map(spec, v.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, v);
  std::uniform_real_distribution<double> pos(5.0, 195.0), len(0.0, 40.0), ang(0.0, 2.0 * std::numbers::pi),
      z(40.0, 160.0);
  int misses = 0, caught = 0;
  constexpr int trials = 2000;
  for (int t = 0; t < trials; ++t) {
    const Vec3 a(pos(rng), pos(rng), z(rng));
    const double l = len(rng), th = ang(rng);
    const Vec3 b(std::clamp(a.x() + l * std::cos(th), 0.0, 200.0), std::clamp(a.y() + l * std::sin(th), 0.0, 200.0),
                 z(rng));
    const bool ok = validator.segment_ok(a, b);
    const auto n = static_cast<std::size_t>(std::ceil(std::max((b - a).norm(), 1e-9) / sample_m));
    bool sampled_bad = false;
    for (std::size_t k = 0; k <= n && !sampled_bad; ++k)
      sampled_bad = !validator.point_ok(a + (double(k) / double(n)) * (b - a));
    if (sampled_bad && ok) ++misses;
    if (sampled_bad) ++caught;
  }
  EXPECT_EQ(misses, 0);
  EXPECT_GT(caught, trials / 10);  // the random segments do hit obstacles
}

TEST(GridDilation, EveryNodeHoldsTheLargestHeightWithinTheMargin) {
  // Own arithmetic: the largest height of the bilinear field over the disc of the margin
  // round each node, measured as a bilinear patch's maximum over a disc is: at a grid
  // node inside it or on its boundary circle (sampled finely here). The dilated node is
  // never below the disc's maximum, and never above the maximum over the circumscribed
  // 16-gon's circle (at most 2 % wider).
  std::mt19937_64 rng(13);
  HeightGrid g(MapBounds{0.0, 60.0, 0.0, 60.0}, 6.0);
  std::uniform_real_distribution<double> h(0.0, 30.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = h(rng);
  constexpr int angles = 7200;
  auto disc_max = [&](double cx, double cy, double r, double& slack) {
    double best = -1e300;
    for (std::size_t j = 0; j < g.rows(); ++j)
      for (std::size_t i = 0; i < g.columns(); ++i)
        if (std::hypot(g.node_x_m(i) - cx, g.node_y_m(j) - cy) <= r) best = std::max(best, g.at(i, j));
    for (int a = 0; a < angles; ++a) {
      const double t = 2.0 * std::numbers::pi * a / angles;
      best = std::max(best, g.bilinear(cx + r * std::cos(t), cy + r * std::sin(t)));
    }
    // Between two boundary samples the field rises at most its slope (30 m per cell
    // along a diagonal) times half their spacing.
    slack = (30.0 * 2.0 / 6.0) * (std::numbers::pi * r / angles);
    return best;
  };
  for (const double r : {2.5, 4.0, 9.0}) {  // inside one cell, nearly a cell, wider than one
    const HeightGrid d = dilate_height_grid(g, r);
    const double wide = r / std::cos(std::numbers::pi / dilation_polygon_sides);
    for (std::size_t j = 0; j < g.rows(); ++j) {
      for (std::size_t i = 0; i < g.columns(); ++i) {
        double slack_in = 0, slack_out = 0;
        const double inner = disc_max(g.node_x_m(i), g.node_y_m(j), r, slack_in);
        const double outer = disc_max(g.node_x_m(i), g.node_y_m(j), wide, slack_out);
        EXPECT_GE(d.at(i, j), inner - 1e-9) << "node " << i << ", " << j << ", r " << r;
        EXPECT_LE(d.at(i, j), outer + slack_out) << "node " << i << ", " << j << ", r " << r;
      }
    }
  }
}

/// Own arithmetic: the largest bilinear height of g over the circumscribed 16-gon of
/// apothem r round c (its edges sampled `per_edge` times each, and the nodes inside it).
double polygon_max(const HeightGrid& g, const Vec2& c, double r, int per_edge) {
  constexpr int sides = dilation_polygon_sides;
  const double half = std::numbers::pi / sides;
  const double circum = r / std::cos(half);
  double best = -1e300;
  for (std::size_t nj = 0; nj < g.rows(); ++nj) {
    for (std::size_t ni = 0; ni < g.columns(); ++ni) {
      const Vec2 q = Vec2(g.node_x_m(ni), g.node_y_m(nj)) - c;
      bool inside = true;
      for (int k = 0; k < sides && inside; ++k)
        inside = q.dot(Vec2(std::cos(2 * half * k), std::sin(2 * half * k))) <= r + 1e-9;
      if (inside) best = std::max(best, g.at(ni, nj));
    }
  }
  for (int k = 0; k < sides; ++k) {
    const Vec2 a = c + circum * Vec2(std::cos(2 * half * k - half), std::sin(2 * half * k - half));
    const Vec2 b = c + circum * Vec2(std::cos(2 * half * k + half), std::sin(2 * half * k + half));
    for (int s = 0; s <= per_edge; ++s) {
      const Vec2 q = a + (double(s) / per_edge) * (b - a);
      best = std::max(best, g.bilinear(q.x(), q.y()));
    }
  }
  return best;
}

TEST(GridDilation, EveryNodeHoldsTheLargestHeightOverItsPolygon) {
  // Tighter than the disc bounds above: the dilation is the maximum over the
  // circumscribed 16-gon itself (polygon_max), so a cell of the stencil that is skipped
  // or walked wrongly shows, wherever its piece holds the maximum.
  std::mt19937_64 rng(17);
  HeightGrid g(MapBounds{0.0, 60.0, 0.0, 60.0}, 6.0);
  std::uniform_real_distribution<double> h(0.0, 30.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = h(rng);
  constexpr int per_edge = 400;
  for (const double r : {2.5, 4.0, 9.0, 14.0}) {
    SCOPED_TRACE(r);
    const HeightGrid d = dilate_height_grid(g, r);
    // Between two samples of an edge the field rises at most its slope (30 m per cell
    // along a diagonal) times half their spacing.
    const double edge_m = 2.0 * r * std::tan(std::numbers::pi / dilation_polygon_sides);
    const double slack = (30.0 * 2.0 / 6.0) * 0.5 * edge_m / per_edge;
    for (std::size_t j = 0; j < g.rows(); ++j) {
      for (std::size_t i = 0; i < g.columns(); ++i) {
        const double best = polygon_max(g, Vec2(g.node_x_m(i), g.node_y_m(j)), r, per_edge);
        EXPECT_GE(d.at(i, j), best - 1e-9) << "node " << i << ", " << j;
        EXPECT_LE(d.at(i, j), best + slack) << "node " << i << ", " << j;
      }
    }
  }
}

TEST(GridDilation, TheCellWithTheHighestBoundNeedNotHoldTheMaximum) {
  // Round the node at (20, 20) of a 10 m grid, margin 4 m (under a cell: one quadrant
  // cell each side): the north-east cell rises as 100 x y (in cell units) to a 100 m
  // corner, the south-west one falls linearly from 34 m at its far corner. Own
  // arithmetic: over the 16-gon the north-east cell reaches about 100 x 0.283^2 = 8.0 m
  // but bounds at 100 x 0.408^2 = 16.6 m (its pieces' box corner); the south-west one
  // reaches 17 x 0.566 = 9.6 m and bounds at 17 x 0.816 = 13.9 m. So the cell with the
  // highest bound is walked first and does not hold the maximum: the others must still be
  // walked, the south-west one first in the stencil's own order.
  HeightGrid g(MapBounds{0.0, 40.0, 0.0, 40.0}, 10.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = 0.0;
  g.at(3, 3) = 100.0;                                       // north-east of the node (2, 2)
  g.at(1, 1) = 34.0, g.at(2, 1) = 17.0, g.at(1, 2) = 17.0;  // the south-west cell: 17 (u + v)
  const double r = 4.0;
  const double best = polygon_max(g, Vec2(20.0, 20.0), r, 4000);
  ASSERT_GT(best, 9.0);  // the south-west cell's, not the north-east's 8 m
  const HeightGrid d = dilate_height_grid(g, r);
  EXPECT_GE(d.at(2, 2), best - 1e-9);
  EXPECT_LE(d.at(2, 2), best + 1e-3);
}

TEST(GridDilation, FlatGroundStaysFlatAndAVoidPoisonsWhatItsMarginReaches) {
  // A plateau with two void (NaN) nodes, one in the middle and one by a corner of the grid:
  // a node's dilation is NaN exactly when its margin polygon (the circumscribed 16-gon the
  // dilation uses) holds a void or crosses a cell with a void corner, and the plateau's
  // height everywhere else, although each plateau node is the highest of its neighbourhood,
  // which lets the dilation skip its stencil on flat ground. Which cells the polygon meets
  // is measured here by sampling its edges.
  HeightGrid g(MapBounds{0.0, 120.0, 0.0, 120.0}, 6.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = 5.0;
  const std::vector<std::pair<std::size_t, std::size_t>> voids{{10, 9}, {1, 19}};
  for (const auto& [vi, vj] : voids) g.at(vi, vj) = std::numeric_limits<double>::quiet_NaN();
  const double s = g.spacing_m();
  auto is_void = [&](long i, long j) {
    // Nodes outside the grid read as the nearest node inside, as the surface does.
    i = std::clamp(i, 0L, long(g.columns()) - 1), j = std::clamp(j, 0L, long(g.rows()) - 1);
    for (const auto& [vi, vj] : voids)
      if (std::size_t(i) == vi && std::size_t(j) == vj) return true;
    return false;
  };
  for (const double r : {4.0, 13.0}) {  // under a cell, and a stencil of several cells
    SCOPED_TRACE(r);
    const HeightGrid d = dilate_height_grid(g, r);
    const int n = dilation_polygon_sides;
    const double half = std::numbers::pi / n, circum = r / std::cos(half);
    std::size_t poisoned = 0, flat = 0;
    for (std::size_t j = 0; j < g.rows(); ++j) {
      for (std::size_t i = 0; i < g.columns(); ++i) {
        const Vec2 c(g.node_x_m(i), g.node_y_m(j));
        bool reads_void = false;
        // A void node inside the polygon (its apothem r bounds the inscribed disc; nodes
        // between r and the circumradius are tested against every edge).
        for (long dj = -4; dj <= 4 && !reads_void; ++dj) {
          for (long di = -4; di <= 4 && !reads_void; ++di) {
            const Vec2 q(di * s, dj * s);
            bool inside = true;
            for (int k = 0; k < n && inside; ++k)
              inside = q.dot(Vec2(std::cos(2 * half * k), std::sin(2 * half * k))) <= r + 1e-9;
            reads_void = inside && is_void(long(i) + di, long(j) + dj);
          }
        }
        // A cell the boundary crosses whose corner is a void.
        for (int k = 0; k < n && !reads_void; ++k) {
          const Vec2 a = c + circum * Vec2(std::cos(2 * half * k - half), std::sin(2 * half * k - half));
          const Vec2 b = c + circum * Vec2(std::cos(2 * half * k + half), std::sin(2 * half * k + half));
          for (int t = 0; t < 400 && !reads_void; ++t) {
            const Vec2 p = a + ((t + 0.5) / 400.0) * (b - a);
            const long ci = long(std::floor(p.x() / s)), cj = long(std::floor(p.y() / s));
            reads_void = is_void(ci, cj) || is_void(ci + 1, cj) || is_void(ci, cj + 1) || is_void(ci + 1, cj + 1);
          }
        }
        if (reads_void) {
          EXPECT_TRUE(std::isnan(d.at(i, j))) << "node " << i << ", " << j;
          ++poisoned;
        } else {
          EXPECT_EQ(d.at(i, j), 5.0) << "node " << i << ", " << j;
          ++flat;
        }
      }
    }
    EXPECT_GE(poisoned, r > 6.0 ? 40u : 8u);
    EXPECT_GT(flat, 300u);
  }
}

}  // namespace
}  // namespace uavplan
