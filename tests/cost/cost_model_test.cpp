#include "uavplan/cost/cost_model.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

MapSpec threat_world() {
  MapSpec spec;
  spec.bounds = {-20000, 20000, -20000, 20000};
  spec.resolution_m = 100;
  // p = 1 / (1 + r^2) with r in km along the x axis (c = d = 1, n = 1).
  spec.threats = {{"sam", 0, 0, 200, 1, 1, 1, 1}};
  return spec;
}

TEST(CostModel, LengthOnlyWhenNoThreats) {
  MapSpec spec = threat_world();
  spec.threats.clear();
  const EquivalentDigitalMap map(spec);
  const CostModel cost(map, {2.0, 5.0});
  const std::vector<Vec3> pts{{0, 0, 100}, {3000, 4000, 100}, {3000, 4000, 1100}};
  const CostBreakdown c = cost.evaluate(pts);
  EXPECT_NEAR(c.length_m, 6000.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.exposure_m, 0.0);
  EXPECT_NEAR(c.total, 12000.0, 1e-9);
}

TEST(CostModel, ExposureIsTheIntegralOfProbability) {
  const EquivalentDigitalMap map(threat_world());
  const CostModel cost(map, {1.0, 10.0});
  // Straight through the centre from -10 km to 10 km: integral of 1/(1+r^2) dr (r in km)
  // = 2 atan(10) km.
  const Vec3 a{-10000, 0, 500}, b{10000, 0, 500};
  const double expected_m = 2.0 * std::atan(10.0) * 1000.0;
  EXPECT_NEAR(cost.segment_exposure_m(a, b), expected_m, 1.0);
  const CostBreakdown c = cost.evaluate(std::vector<Vec3>{a, b});
  EXPECT_NEAR(c.length_m, 20000.0, 1e-9);
  EXPECT_NEAR(c.total, 20000.0 + 10.0 * c.exposure_m, 1e-9);
  EXPECT_NEAR(cost.segment_cost(a, b), c.total, 1e-9);
}

TEST(CostModel, JIsAdditiveOverSegmentsAndBoundedBelow) {
  const EquivalentDigitalMap map(threat_world());
  const CostModel cost(map, {1.0, 3.0});
  const std::vector<Vec3> pts{{-8000, -3000, 400}, {-1000, 2000, 400}, {6000, -1000, 400}};
  const CostBreakdown whole = cost.evaluate(pts);
  EXPECT_NEAR(whole.total, cost.segment_cost(pts[0], pts[1]) + cost.segment_cost(pts[1], pts[2]), 1e-9);
  EXPECT_LE(cost.lower_bound(pts[0], pts[2]), whole.total);
  EXPECT_GT(whole.exposure_m, 0.0);
}

TEST(CostModel, ExposureIsWithinItsStatedToleranceOnLinesAndArcs) {
  // Against a fine midpoint sum of the threat probability (10^5 points per piece): the
  // adaptive quadrature stays within CostModel::exposure_tolerance_m.
  const EquivalentDigitalMap map(threat_world());
  const CostModel cost(map, {1.0, 3.0});
  auto fine = [&](const PathPiece& p) {
    constexpr int n = 100000;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const double u = (k + 0.5) / n;
      sum += map.threat_probability(p.at(u)) * std::hypot(p.horizontal_length_m, p.z.slope(u)) / n;
    }
    return sum;
  };
  PathPiece arc;
  arc.shape = PathPiece::Shape::Arc;
  arc.centre = {3500, 3000};
  arc.radius_m = 800;
  arc.start_angle_rad = -1.0;
  arc.sweep_rad = 2.2;
  arc.horizontal_length_m = 800 * 2.2;
  arc.z = {300, 150, -40};
  for (const PathPiece& p : {PathPiece::line({1000, 2500, 300}, {7000, 3500, 500}, 0), arc}) {
    const double expected = fine(p);
    EXPECT_GT(expected, 10.0);  // the pieces do pass through the threat
    EXPECT_NEAR(cost.piece_exposure_m(p), expected, CostModel::exposure_tolerance_m);
  }
}

// A leg's exposure asks the map for the quadrature's first 17 samples in one call; that
// must change no value. Against adaptive Simpson written out here (the same rule: 8
// panels before the error estimate may stop it, at most 20 levels) with one point query
// per sample: the same bits.
template <class F>
double adaptive_simpson(F& f, double lo, double f_lo, double mid, double f_mid, double hi, double f_hi, double whole,
                        double tol, int level) {
  const double lm = 0.5 * (lo + mid), rm = 0.5 * (mid + hi);
  const double f_lm = f(lm), f_rm = f(rm);
  const double left = (mid - lo) / 6.0 * (f_lo + 4.0 * f_lm + f_mid);
  const double right = (hi - mid) / 6.0 * (f_mid + 4.0 * f_rm + f_hi);
  const double delta = left + right - whole;
  if (level >= 20 || (level >= 3 && std::abs(delta) <= 15.0 * tol)) return left + right + delta / 15.0;
  return adaptive_simpson(f, lo, f_lo, lm, f_lm, mid, f_mid, left, 0.5 * tol, level + 1) +
         adaptive_simpson(f, mid, f_mid, rm, f_rm, hi, f_hi, right, 0.5 * tol, level + 1);
}

/// threat_world with a second threat of another shape and exponent (pow, not n = 1).
MapSpec two_threat_world() {
  MapSpec spec = threat_world();
  spec.threats.push_back({"radar", 4000, -2500, 150, 1.5, 2, 0.5, 2});
  return spec;
}

/// The rule over [0, 1], as CostModel starts it.
template <class F>
double adaptive_simpson(F&& f, double tol) {
  const double f0 = f(0.0), fm = f(0.5), f1 = f(1.0);
  return adaptive_simpson(f, 0.0, f0, 0.5, fm, 1.0, f1, (f0 + 4.0 * fm + f1) / 6.0, tol, 1);
}

TEST(CostModel, ALegsExposureIsAdaptiveSimpsonOfThePointQueriesBitForBit) {
  const EquivalentDigitalMap map(two_threat_world());
  const CostModel cost(map, {1.0, 3.0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-12000, 12000), z(100, 900);
  for (int k = 0; k < 40; ++k) {
    const Vec3 a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
    const Vec3 d = b - a;
    const double len = d.norm();
    // a + 0 d and a + 1 d are the points CostModel samples at u = 0 and 1.
    const double expected = len * adaptive_simpson([&](double u) { return map.threat_probability(a + u * d); },
                                                   CostModel::exposure_tolerance_m / len);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(cost.segment_exposure_m(a, b)), std::bit_cast<std::uint64_t>(expected))
        << "leg " << k << ": " << cost.segment_exposure_m(a, b) << " against " << expected;
  }
}

// The same for a flown piece (an arc climbing on a parabola), whose integrand is p times
// the 3D length element.
TEST(CostModel, APiecesExposureIsAdaptiveSimpsonOfThePointQueriesBitForBit) {
  const EquivalentDigitalMap map(two_threat_world());
  const CostModel cost(map, {1.0, 3.0});
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> xy(-8000, 8000), radius(300, 3000), angle(-3.0, 3.0), z(100, 900);
  for (int k = 0; k < 30; ++k) {
    PathPiece arc;
    arc.shape = PathPiece::Shape::Arc;
    arc.centre = {xy(rng), xy(rng)};
    arc.radius_m = radius(rng);
    arc.start_angle_rad = angle(rng);
    arc.sweep_rad = 0.5 * angle(rng);
    arc.horizontal_length_m = arc.radius_m * std::abs(arc.sweep_rad);
    arc.z = {z(rng), 0.1 * z(rng), -0.05 * z(rng)};
    const double expected = adaptive_simpson(
        [&](double u) {
          return map.threat_probability(arc.at(u)) * std::hypot(arc.horizontal_length_m, arc.z.slope(u));
        },
        CostModel::exposure_tolerance_m);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(cost.piece_exposure_m(arc)), std::bit_cast<std::uint64_t>(expected))
        << "arc " << k << ": " << cost.piece_exposure_m(arc) << " against " << expected;
  }
}

}  // namespace
}  // namespace uavplan
