// A floor dilated where it is read (FloorBuild::on_demand) answers every query as one
// dilated whole, and the memory budget bounds a map's size in place of a node cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "uavplan/map/clearance_floor_bounds.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/map_memory_budget.hpp"

#include "../support/same_bits.hpp"

namespace uavplan {
namespace {

using test_support::same_bits;

/// Rough hills, a threat and a tower on 200 x 150 nodes: the floor differs from the ground
/// nearly everywhere, so a node read before it was dilated shows.
MapSpec hills(FloorBuild how) {
  MapSpec spec;
  spec.bounds = {0.0, 20000.0, 0.0, 15000.0};
  spec.resolution_m = 100.0;
  spec.base_terrain = BaseTerrain{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  spec.peaks = {{"a", 6000, 5000, 900, 1500, 1200}, {"b", 14000, 9000, 700, 900, 2000}};
  spec.threats = {{"radar", 10000, 7000, 400.0, 1.0, 1.0, 1.0, 1.0}};
  spec.buildings = {{"tower", {{3000, 3000}, {3300, 3000}, {3300, 3400}, {3000, 3400}}, 900.0}};
  spec.floor_build = how;
  return spec;
}

TEST(FloorBuild, QueriesOnAFloorDilatedWhereReadAreThoseOfAWholeOne) {
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  ASSERT_TRUE(whole.floor_dilated_everywhere());
  ASSERT_FALSE(lazy.floor_dilated_everywhere());
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> x(-500.0, 20500.0), y(-500.0, 15500.0), z(0.0, 1500.0);
  const PieceQuery precise{};
  for (int k = 0; k < 300; ++k) {
    const Vec3 a(x(rng), y(rng), z(rng)), b(x(rng), y(rng), z(rng));
    ASSERT_TRUE(same_bits(whole.clearance_floor_m(a.x(), a.y()), lazy.clearance_floor_m(a.x(), a.y())));
    ASSERT_EQ(whole.floor_clears(a.x(), a.y(), a.z(), 40.0), lazy.floor_clears(a.x(), a.y(), a.z(), 40.0));
    const PathPiece piece = PathPiece::line(a, b, 0);
    const PieceExtremum pw = whole.max_floor_excess(piece, precise), pl = lazy.max_floor_excess(piece, precise);
    ASSERT_TRUE(same_bits(pw.value, pl.value));
    ASSERT_TRUE(same_bits(pw.u, pl.u));
    const MapBounds box{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())};
    ASSERT_TRUE(same_bits(whole.floor_upper_bound_m(box), lazy.floor_upper_bound_m(box)));
    const std::vector<Vec3> points{a, b, 0.5 * (a + b)};
    std::vector<double> sw(3), sl(3);
    whole.clearance_shortfalls_m(points, 40.0, sw);
    lazy.clearance_shortfalls_m(points, 40.0, sl);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(same_bits(sw[i], sl[i]));
  }
}

TEST(FloorBuild, ACopyOfAFloorDilatedWhereReadGoesOnExactly) {
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  (void)lazy.clearance_floor_m(6000, 5000);
  EquivalentDigitalMap copy = lazy;  // a flight's map
  copy.add_threat({"pop-up", 6500, 5200, 600.0, 1.0, 1.0, 1.0, 1.0});
  EquivalentDigitalMap whole_copy = whole;
  whole_copy.add_threat({"pop-up", 6500, 5200, 600.0, 1.0, 1.0, 1.0, 1.0});
  for (double px = 4000; px <= 9000; px += 137) {
    for (double py = 3000; py <= 8000; py += 149) {
      ASSERT_TRUE(same_bits(copy.clearance_floor_m(px, py), whole_copy.clearance_floor_m(px, py)));
      ASSERT_TRUE(same_bits(lazy.clearance_floor_m(px, py), whole.clearance_floor_m(px, py)));
    }
  }
}

TEST(FloorBuild, ThresholdedFloorBoundsRuleOutTheSameCellsWithoutDilatingTheRest) {
  const EquivalentDigitalMap whole(hills(FloorBuild::whole), 150.0);
  const EquivalentDigitalMap lazy(hills(FloorBuild::on_demand), 150.0);
  constexpr std::size_t columns = 40, rows = 30;
  std::vector<double> plain(columns * rows), thresholded(columns * rows);
  // Only the peaks and the tower rise above 600 m: most cells are settled by the bound.
  const double level = 600.0;
  clearance_floor_lower_bounds(whole, -100.0, -100.0, 510.0, columns, rows, plain);
  clearance_floor_lower_bounds(lazy, -100.0, -100.0, 510.0, columns, rows, thresholded, level);
  std::size_t above = 0, below = 0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    ASSERT_EQ(plain[k] > level, thresholded[k] > level) << "cell " << k;
    ASSERT_LE(thresholded[k], plain[k]) << "a bound above the plain one, cell " << k;
    (plain[k] > level ? above : below) += 1;
  }
  // Both answers occur, so the comparison decides something.
  EXPECT_GT(above, 0u);
  EXPECT_GT(below, 0u);
  EXPECT_FALSE(lazy.floor_dilated_everywhere());
}

TEST(HeightGridStorage, AGridStoredInTilesAnswersAsOneStoredInRows) {
  // 1,100 x 1,000 nodes, over tiled_storage_min_nodes: stored in 32 x 32 tiles, the last
  // ones partial. Its twin of the same values is cut into grids of rows (each under the
  // threshold) to compare against: nodes, bilinear heights, node extremes and summaries.
  const double spacing = 10.0;
  HeightGrid tiled(MapBounds{0.0, 10990.0, 0.0, 9990.0}, spacing);
  ASSERT_EQ(tiled.columns(), 1100u);
  ASSERT_EQ(tiled.rows(), 1000u);
  ASSERT_GT(double(tiled.columns()) * double(tiled.rows()), HeightGrid::tiled_storage_min_nodes);
  // Rows 300..699 only, 1,100 x 400 = 440,000 nodes: stored in rows.
  HeightGrid rows(MapBounds{0.0, 10990.0, 3000.0, 6990.0}, spacing);
  ASSERT_LE(double(rows.columns()) * double(rows.rows()), HeightGrid::tiled_storage_min_nodes);
  const auto h = [](std::size_t i, std::size_t j) {
    return std::sin(0.013 * double(i)) * 300.0 + 0.7 * double(j % 97);
  };
  for (std::size_t j = 0; j < tiled.rows(); ++j)
    for (std::size_t i = 0; i < tiled.columns(); ++i) tiled.at(i, j) = h(i, j);
  for (std::size_t j = 0; j < rows.rows(); ++j)
    for (std::size_t i = 0; i < rows.columns(); ++i) rows.at(i, j) = h(i, j + 300);
  tiled.rebuild_summary();
  rows.rebuild_summary();
  for (std::size_t j = 0; j < tiled.rows(); ++j)
    for (std::size_t i = 0; i < tiled.columns(); ++i)
      ASSERT_EQ(std::as_const(tiled).at(i, j), h(i, j)) << i << ", " << j;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0.0, 10900.0), size(0.0, 400.0);
  // y on eighths of a cell, so that both grids' offsets from their own edges divide
  // exactly and the bilinear weights are the same bits.
  std::uniform_int_distribution<int> cell(5, 385), eighth(0, 7);
  for (int k = 0; k < 500; ++k) {
    const double x0 = x(rng), y0 = 3000.0 + 10.0 * cell(rng) + 1.25 * eighth(rng);
    ASSERT_TRUE(same_bits(tiled.bilinear(x0, y0), rows.bilinear(x0, y0)));
    const MapBounds box{x0, std::min(x0 + size(rng), 10990.0), y0, std::min(y0 + size(rng), 6990.0)};
    ASSERT_EQ(tiled.max_node_in(box), rows.max_node_in(box));
    ASSERT_EQ(tiled.min_node_in(box), rows.min_node_in(box));
  }
}

TEST(MapMemoryBudget, AMapOverItsBudgetIsRefusedBeforeAnythingIsAllocated) {
  MapSpec spec;
  spec.bounds = {0.0, 1.0e6, 0.0, 1.0e6};
  spec.resolution_m = 1.0;  // 10^12 nodes: terabytes
  try {
    const EquivalentDigitalMap map(spec);
    FAIL() << "a map of 10^12 nodes was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more than the memory budget"), std::string::npos) << e.what();
  }
  // The estimate is 8 bytes a node for each grid kept, and a budget admits what fits.
  spec.bounds = {0.0, 10000.0, 0.0, 10000.0};
  spec.resolution_m = 100.0;
  const double nodes = HeightGrid::node_count(spec.bounds, spec.resolution_m);
  EXPECT_NEAR(map_grid_bytes(spec), nodes * 3.0 * 8.0 * (1.0 + 2.0 / 64.0), 1e-6);
  spec.threats = {{"t", 5000, 5000, 300.0, 1.0, 1.0, 1.0, 1.0}};
  EXPECT_NEAR(map_grid_bytes(spec), nodes * 5.0 * 8.0 * (1.0 + 2.0 / 64.0), 1e-6);
  spec.memory_budget_bytes = map_grid_bytes(spec);
  EXPECT_NO_THROW(EquivalentDigitalMap{spec});
  spec.memory_budget_bytes = map_grid_bytes(spec) - 1.0;
  EXPECT_THROW(EquivalentDigitalMap{spec}, std::invalid_argument);
}

}  // namespace
}  // namespace uavplan
