// A threat grid adds to the exposure integral (eq. 13's P_i) what this test's own
// integral of the combined probability says: the grid by its own bilinear blend of the
// raw values, integrated piece by piece between the grid lines the segment crosses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {
namespace {

constexpr double grid_x0 = 1000.0, grid_y0 = 500.0, spacing = 200.0;
constexpr int columns = 16, rows = 11;

struct World {
  std::vector<double> values;
  MapSpec spec;
};

World world(bool with_grid) {
  World w;
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  w.values.resize(columns * rows);
  for (double& v : w.values) v = unit(rng);
  w.spec.bounds = {0, 5000, 0, 3000};
  w.spec.resolution_m = 50;
  w.spec.horizontal_unit_m = 1000;
  w.spec.threats = {{"sam", 2500, 1500, 50, 1, 2, 2, 1}};  // p = 1 / (1 + 2 r^2), r in km
  if (with_grid)
    w.spec.threat_grid = std::make_shared<const ThreatGrid>(grid_x0, grid_y0, spacing, columns, rows, w.values);
  return w;
}

double own_grid_probability(const std::vector<double>& values, double x, double y) {
  const double u = (x - grid_x0) / spacing, v = (y - grid_y0) / spacing;
  if (!(u >= 0 && u <= columns - 1 && v >= 0 && v <= rows - 1)) return 0.0;
  const int i = std::min(int(u), columns - 2), j = std::min(int(v), rows - 2);
  const double fu = u - i, fv = v - j;
  auto at = [&](int ii, int jj) { return values[std::size_t(jj * columns + ii)]; };
  return (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) + (1 - fu) * fv * at(i, j + 1) +
         fu * fv * at(i + 1, j + 1);
}

double own_threat_probability(double x, double y) {
  const double dx = (x - 2500.0) / 1000.0, dy = (y - 1500.0) / 1000.0;
  return 1.0 / (1.0 + 2.0 * dx * dx + 2.0 * dy * dy);
}

/// The exposure of a -> b: between consecutive grid-line crossings the grid's blend is a
/// quadratic in the parameter, so composite 3-point Gauss-Legendre on each piece is exact
/// for it and converged for the smooth analytic threat; it samples no piece's ends, where
/// the grid's edge is a jump to 0.
double own_exposure_m(const std::vector<double>* grid, const Vec3& a, const Vec3& b) {
  std::vector<double> cuts{0.0, 1.0};
  for (int i = 0; i < columns; ++i) {
    const double t = (grid_x0 + i * spacing - a.x()) / (b.x() - a.x());
    if (t > 0.0 && t < 1.0) cuts.push_back(t);
  }
  for (int j = 0; j < rows; ++j) {
    const double t = (grid_y0 + j * spacing - a.y()) / (b.y() - a.y());
    if (t > 0.0 && t < 1.0) cuts.push_back(t);
  }
  std::sort(cuts.begin(), cuts.end());
  auto p = [&](double t) {
    const Vec3 q = a + t * (b - a);
    const double pt = own_threat_probability(q.x(), q.y());
    const double pg = grid ? own_grid_probability(*grid, q.x(), q.y()) : 0.0;
    return 1.0 - (1.0 - pt) * (1.0 - pg);
  };
  double sum = 0.0;
  for (std::size_t k = 1; k < cuts.size(); ++k) {
    const double t0 = cuts[k - 1], t1 = cuts[k];
    constexpr int panels = 64;
    const double h = (t1 - t0) / panels;
    const double off = 0.5 * h * std::sqrt(0.6);
    for (int m = 0; m < panels; ++m) {
      const double c = t0 + (m + 0.5) * h;
      sum += h / 18.0 * (5.0 * p(c - off) + 8.0 * p(c) + 5.0 * p(c + off));
    }
  }
  return sum * (b - a).norm();
}

TEST(ThreatGridExposure, AddsWhatTheIntegralOfTheCombinedProbabilitySays) {
  const World with = world(true), without = world(false);
  const EquivalentDigitalMap map(with.spec), bare(without.spec);
  const CostModel cost(map, {1.0, 10.0}), bare_cost(bare, {1.0, 10.0});
  // Diagonally across the grid and through the analytic threat, and along a grid row.
  for (const auto& [a, b] :
       {std::pair{Vec3(300, 200, 400), Vec3(4700, 2900, 600)}, std::pair{Vec3(800, 1300, 400), Vec3(4600, 1300, 400)},
        std::pair{Vec3(1500, 2800, 300), Vec3(3900, 300, 900)}}) {
    const double expected_with = own_exposure_m(&with.values, a, b);
    const double expected_without = own_exposure_m(nullptr, a, b);
    const double got_with = cost.segment_exposure_m(a, b);
    const double got_without = bare_cost.segment_exposure_m(a, b);
    EXPECT_NEAR(got_without, expected_without, 0.01);
    EXPECT_NEAR(got_with, expected_with, 0.01);
    // The grid really is in the way: it adds hundreds of metres of exposure.
    EXPECT_GT(expected_with - expected_without, 100.0);
    EXPECT_NEAR(got_with - got_without, expected_with - expected_without, 0.02);
    const CostBreakdown c = cost.evaluate(std::vector<Vec3>{a, b});
    EXPECT_NEAR(c.total, (b - a).norm() + 10.0 * expected_with, 0.1);
  }
}

TEST(ThreatGridExposure, APathOutsideTheGridIsNotChargedForIt) {
  const World with = world(true), without = world(false);
  const EquivalentDigitalMap map(with.spec), bare(without.spec);
  const Vec3 a(100, 2900, 400), b(4900, 2900, 400);  // north of the grid's last row (y 2500)
  // The same integral, started from the grid's finer panels: equal within the tolerance.
  EXPECT_NEAR(CostModel(map, {}).segment_exposure_m(a, b), CostModel(bare, {}).segment_exposure_m(a, b),
              CostModel::exposure_tolerance_m);
}

TEST(ThreatGridExposure, OneHotCellOnALongLegIsNotMissedBetweenSamples) {
  // A single node at 1 on a 25 m grid, 9 km from the start of a 20 km leg: a quadrature
  // that trusted its first 17 samples (1.25 km apart) would read nothing there.
  std::vector<double> values(401 * 5, 0.0);
  values[2 * 401 + 360] = 1.0;  // node (360, 2): (9000, 1000)
  MapSpec spec;
  spec.bounds = {0, 20000, 0, 2000};
  spec.resolution_m = 100;
  spec.threat_grid = std::make_shared<const ThreatGrid>(0.0, 950.0, 25.0, 401, 5, values);
  const EquivalentDigitalMap map(spec);
  const Vec3 a(0, 1000, 300), b(20000, 1000, 300);
  // Along the node's row the blend is a hat of half-width 25 m: 25 m of exposure.
  EXPECT_NEAR(CostModel(map, {}).segment_exposure_m(a, b), 25.0, 1e-3);
  EXPECT_EQ(CostModel(map, {}).probability_detail_m(), 25.0);
}

}  // namespace
}  // namespace uavplan
