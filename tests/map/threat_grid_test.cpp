// A user's threat-probability grid: bilinear between its nodes, 0 outside them, refused
// by name when it is no probability grid, and combined with the analytic threats in the
// map's probability as one more factor of eq. 11's product.
#include "uavplan/map/threat_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

// 3 columns x 2 rows, spacing 100 m from (1000, 2000): values[j * 3 + i].
ThreatGrid small_grid() { return ThreatGrid(1000.0, 2000.0, 100.0, 3, 2, {0.0, 0.2, 0.4, 1.0, 0.6, 0.0}); }

TEST(ThreatGrid, IsItsNodesAtTheNodesBilinearBetweenAndZeroOutside) {
  const ThreatGrid g = small_grid();
  EXPECT_EQ(g.probability(1000.0, 2000.0), 0.0);
  EXPECT_EQ(g.probability(1200.0, 2000.0), 0.4);
  EXPECT_EQ(g.probability(1000.0, 2100.0), 1.0);
  EXPECT_EQ(g.probability(1200.0, 2100.0), 0.0);  // the far corner belongs to the last cell
  // Cell (0, 0) at (u, v) = (0.25, 0.5): bottom 0.05, top 0.9, blend 0.475.
  EXPECT_NEAR(g.probability(1025.0, 2050.0), 0.475, 1e-15);
  // Cell (1, 0) at (0.5, 0.5): bottom 0.3, top 0.3.
  EXPECT_NEAR(g.probability(1150.0, 2050.0), 0.3, 1e-15);
  for (const auto& [x, y] :
       {std::pair{999.9, 2050.0}, std::pair{1200.1, 2050.0}, std::pair{1100.0, 1999.9}, std::pair{1100.0, 2100.1}}) {
    EXPECT_EQ(g.probability(x, y), 0.0) << x << ", " << y;
  }
  EXPECT_EQ(g.probability(std::nan(""), 2050.0), 0.0);
  EXPECT_EQ(g.bounds(), (MapBounds{1000.0, 1200.0, 2000.0, 2100.0}));
}

TEST(ThreatGrid, RefusesWhatIsNoProbabilityGridNamingTheField) {
  auto field_of = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "<mine>");
      return e.field();
    }
    return "(accepted)";
  };
  const std::vector<double> four{0.1, 0.2, 0.3, 0.4};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 2, 2, {0.1, 0.2, nan, 0.4}, "<mine>"); }), "probabilities[1][0]");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 2, 2, {0.1, 1.5, 0.3, 0.4}, "<mine>"); }), "probabilities[0][1]");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 2, 2, {0.1, 0.2, 0.3, -0.01}, "<mine>"); }), "probabilities[1][1]");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 0.0, 2, 2, four, "<mine>"); }), "spacing");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, -5.0, 2, 2, four, "<mine>"); }), "spacing");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, nan, 2, 2, four, "<mine>"); }), "spacing");
  EXPECT_EQ(field_of([&] { ThreatGrid(nan, 0, 10, 2, 2, four, "<mine>"); }), "x_min/y_min");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 4, 1, four, "<mine>"); }), "probabilities");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 3, 2, four, "<mine>"); }), "probabilities");
  EXPECT_EQ(field_of([&] { ThreatGrid(0, 0, 10, 2, 2, four, "<mine>"); }), "(accepted)");
}

TEST(ThreatGrid, CombinesWithTheAnalyticThreatsAsOneMoreFactorOfTheProduct) {
  MapSpec spec;
  spec.bounds = {0, 4000, 0, 4000};
  spec.resolution_m = 50;
  spec.horizontal_unit_m = 1000;
  spec.threats = {{"sam", 2000, 2000, 100, 1, 1, 1, 1}};  // p = 1 / (1 + r^2), r in km
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> values(21 * 11);
  for (double& v : values) v = unit(rng);
  spec.threat_grid = std::make_shared<const ThreatGrid>(500.0, 1000.0, 100.0, 21, 11, values);
  const EquivalentDigitalMap map(spec, 20.0);

  std::vector<Vec3> points;
  for (int k = 0; k < 200; ++k) points.emplace_back(4000.0 * unit(rng), 4000.0 * unit(rng), 300.0);
  std::vector<double> batch(points.size());
  map.threat_probabilities(points, batch);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double x = points[k].x(), y = points[k].y();
    const double r_km = std::hypot(x - 2000.0, y - 2000.0) / 1000.0;
    const double p_threat = 1.0 / (1.0 + r_km * r_km);
    // The grid by this test's own bilinear blend of the raw values.
    double p_grid = 0.0;
    const double u = (x - 500.0) / 100.0, v = (y - 1000.0) / 100.0;
    if (u >= 0 && u <= 20 && v >= 0 && v <= 10) {
      const int i = std::min(int(u), 19), j = std::min(int(v), 9);
      const double fu = u - i, fv = v - j;
      auto at = [&](int ii, int jj) { return values[std::size_t(jj * 21 + ii)]; };
      p_grid = (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) + (1 - fu) * fv * at(i, j + 1) +
               fu * fv * at(i + 1, j + 1);
    }
    const double expected = 1.0 - (1.0 - p_threat) * (1.0 - p_grid);
    EXPECT_NEAR(map.threat_probability(points[k]), expected, 1e-12) << x << ", " << y;
    EXPECT_EQ(batch[k], map.threat_probability(points[k]));  // the batch is the same bits
  }
  // A threat grid is no obstacle: the equivalent height is the map's without it.
  MapSpec bare = spec;
  bare.threat_grid.reset();
  const EquivalentDigitalMap without(bare, 20.0);
  for (const Vec3& p : points) EXPECT_EQ(map.clearance_floor_m(p.x(), p.y()), without.clearance_floor_m(p.x(), p.y()));
}

}  // namespace
}  // namespace uavplan
