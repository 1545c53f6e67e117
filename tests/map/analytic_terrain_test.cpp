#include "uavplan/map/analytic_terrain.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "uavplan/map/threat.hpp"

namespace uavplan {
namespace {

TEST(AnalyticTerrain, Eq8MatchesHandComputedValue) {
  // Paper mountain coefficients; at (3 km, 4 km) r = 5 (values by hand):
  // sin(5) + 0.3 sin 3 + 0.6 cos 1 + 0.4 cos 4 + 0.5 sin 1.75
  const BaseTerrain base{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  const AnalyticTerrain terrain(base, {}, 1000.0);
  const double z1 =
      std::sin(5.0) + 0.3 * std::sin(3.0) + 0.6 * std::cos(1.0) + 0.4 * std::cos(4.0) + 0.5 * std::sin(1.75);
  EXPECT_NEAR(z1, -0.36187, 1e-5);
  EXPECT_NEAR(terrain.base_height_m(3000.0, 4000.0), 120.0 * (z1 + 2.5), 1e-9);
  EXPECT_NEAR(terrain.base_height_m(3000.0, 4000.0), 256.575, 1e-3);
}

TEST(AnalyticTerrain, Eq9PeaksSumAndDecay) {
  const AnalyticTerrain terrain(
      std::nullopt, {{"p1", 10000, 8000, 1900, 4000, 4000}, {"p2", 18000, 16000, 2300, 5000, 3500}}, 1000.0);
  // At a peak centre the other peak adds exp(-(8/5)^2 - (8/3.5)^2) * 2300.
  const double other = 2300.0 * std::exp(-std::pow(8.0 / 5.0, 2) - std::pow(8.0 / 3.5, 2));
  EXPECT_NEAR(terrain.peaks_height_m(10000, 8000), 1900.0 + other, 1e-9);
  // One attenuation length away along x the peak is down by e^-1.
  EXPECT_NEAR(terrain.peaks_height_m(14000, 8000),
              1900.0 * std::exp(-1.0) + 2300.0 * std::exp(-std::pow(4.0 / 5.0, 2) - std::pow(8.0 / 3.5, 2)), 1e-9);
  // No base terrain: eq. 12's max is the peaks alone.
  EXPECT_DOUBLE_EQ(terrain.height_m(14000, 8000), terrain.peaks_height_m(14000, 8000));
}

TEST(Threat, Eq10HeightAndProbability) {
  const Threat t{"radar", 32000, 15000, 1200.0, 1.0, 0.5, 0.25, 2.0};
  // dx = 2 km, dy = 2 km: D = 1 + 0.5*4 + 0.25*4 = 4, f = 1200 / 16 = 75 m, p = (1/4)^2.
  EXPECT_NEAR(t.height_m(34000, 17000, 1000.0), 75.0, 1e-12);
  EXPECT_NEAR(t.probability(34000, 17000, 1000.0), 1.0 / 16.0, 1e-12);
  EXPECT_NEAR(t.height_m(32000, 15000, 1000.0), 1200.0, 1e-12);
  EXPECT_NEAR(t.probability(32000, 15000, 1000.0), 1.0, 1e-12);
  const Vec2 half = t.support_half_extent_m(75.0, 1000.0);
  // f = 75 where D = 4: along x alone 0.5 dx^2 = 3 -> dx = sqrt(6) km.
  EXPECT_NEAR(half.x(), std::sqrt(6.0) * 1000.0, 1e-6);
  EXPECT_NEAR(half.y(), std::sqrt(12.0) * 1000.0, 1e-6);
}

}  // namespace
}  // namespace uavplan
