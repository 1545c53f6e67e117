// distance_to_ellipse (the sensor's reach of an elongated threat) against the nearest of
// 100,000 points of the boundary, by the test's own arithmetic.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "uavplan/map/shape_intervals.hpp"

namespace uavplan {
namespace {

double brute_force(const Vec2& p, const Vec2& c, const Vec2& h) {
  const double u = (p.x() - c.x()) / h.x(), v = (p.y() - c.y()) / h.y();
  if (u * u + v * v <= 1.0) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  constexpr int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    best = std::min(best, (p - Vec2(c.x() + h.x() * std::cos(a), c.y() + h.y() * std::sin(a))).norm());
  }
  return best;
}

TEST(EllipseDistance, MatchesTheNearestBoundaryPointOfRandomEllipses) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> axis(1.0, 5000.0), where(-12000.0, 12000.0);
  for (int k = 0; k < 60; ++k) {
    const Vec2 c(where(rng), where(rng)), h(axis(rng), axis(rng)), p(where(rng), where(rng));
    const double exact = distance_to_ellipse(p, c, h);
    // The boundary sampled every 2 pi a / 1e5 <= 0.32 m: within that of the truth.
    EXPECT_NEAR(exact, brute_force(p, c, h), 0.35) << "ellipse " << k;
    EXPECT_LE(exact, brute_force(p, c, h) + 1e-6);  // never farther than a boundary point
  }
}

TEST(EllipseDistance, InsideIsZeroAndDegenerateAxesAreSegments) {
  EXPECT_EQ(distance_to_ellipse({10, 5}, {0, 0}, {100, 10}), 0.0);
  EXPECT_NEAR(distance_to_ellipse({0, 50}, {0, 0}, {100, 10}), 40.0, 1e-9);
  EXPECT_NEAR(distance_to_ellipse({130, 0}, {0, 0}, {100, 10}), 30.0, 1e-9);
  EXPECT_NEAR(distance_to_ellipse({130, 40}, {0, 0}, {100, 0}), 50.0, 1e-9);  // a segment
  EXPECT_NEAR(distance_to_ellipse({3, 4}, {0, 0}, {0, 0}), 5.0, 1e-12);       // a point
}

}  // namespace
}  // namespace uavplan
