// highest_ground_under: where roofs given above the ground stand, and which roofs the
// ground buries (map/footprint_ground.hpp).
#include "uavplan/map/footprint_ground.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "uavplan/map/terrain_source.hpp"

namespace uavplan {
namespace {

/// Ground from a formula, counting how often it is asked.
class FormulaGround final : public TerrainSource {
 public:
  explicit FormulaGround(std::function<double(double, double)> f) : f_(std::move(f)) {}
  double height_m(double x_m, double y_m) const override {
    ++calls;
    return f_(x_m, y_m);
  }
  mutable std::size_t calls = 0;

 private:
  std::function<double(double, double)> f_;
};

const MapBounds grid{0, 100, 0, 100};
constexpr double spacing_m = 10.0;

TEST(HighestGroundUnder, APlaneIsHighestAtAVertex) {
  const FormulaGround plane([](double x, double y) { return 2.0 * x + 0.5 * y + 100.0; });
  const std::vector<Vec2> footprint{{21, 33}, {47, 31}, {52, 58}, {25, 61}};
  const FootprintGround g = highest_ground_under(footprint, plane, grid, spacing_m);
  EXPECT_EQ(g.where, Vec2(52, 58));
  EXPECT_DOUBLE_EQ(g.height_m, 2.0 * 52 + 0.5 * 58 + 100.0);
}

TEST(HighestGroundUnder, AHillInsideIsFoundAtAGridNode) {
  // The top at node (40, 50), far from every vertex.
  const FormulaGround hill([](double x, double y) { return 300.0 - (x - 40) * (x - 40) - (y - 50) * (y - 50); });
  const std::vector<Vec2> footprint{{11, 12}, {78, 14}, {81, 83}, {13, 79}};
  const FootprintGround g = highest_ground_under(footprint, hill, grid, spacing_m);
  EXPECT_EQ(g.where, Vec2(40, 50));
  EXPECT_DOUBLE_EQ(g.height_m, 300.0);
}

TEST(HighestGroundUnder, ARidgeUnderASliverIsFoundWhereTheEdgesCrossTheGrid) {
  // A sliver between two rows of nodes holds no node: the ridge along x = 50 shows where its
  // long edges cross that column of the grid.
  const FormulaGround ridge([](double x, double) { return 200.0 - std::abs(x - 50); });
  const std::vector<Vec2> sliver{{5, 12}, {95, 12}, {95, 18}, {5, 18}};
  const FootprintGround g = highest_ground_under(sliver, ridge, grid, spacing_m);
  EXPECT_DOUBLE_EQ(g.height_m, 200.0);
  EXPECT_EQ(g.where.x(), 50.0);
}

TEST(HighestGroundUnder, NodesOutsideAConcaveFootprintAreNotCounted) {
  // A U around a hill at (50, 70): the hill is in the U's notch, not under the building.
  const FormulaGround hill([](double x, double y) { return 500.0 - (x - 50) * (x - 50) - (y - 70) * (y - 70); });
  const std::vector<Vec2> u{{15, 15}, {85, 15}, {85, 85}, {65, 85}, {65, 35}, {35, 35}, {35, 85}, {15, 85}};
  const FootprintGround g = highest_ground_under(u, hill, grid, spacing_m);
  // The nearest the U comes to the hill is its inner walls at x = 35 and 65, at y = 70.
  EXPECT_DOUBLE_EQ(g.height_m, 500.0 - 15 * 15);
  EXPECT_EQ(g.where.y(), 70.0);
}

TEST(HighestGroundUnder, OutsideTheGridOnlyTheVerticesCount) {
  const FormulaGround plane([](double x, double y) { return x + y; });
  const std::vector<Vec2> footprint{{200, 200}, {260, 200}, {260, 230}};
  const FootprintGround g = highest_ground_under(footprint, plane, grid, spacing_m);
  EXPECT_EQ(g.where, Vec2(260, 230));
  EXPECT_EQ(plane.calls, 3u);
}

TEST(HighestGroundUnder, AFootprintTheSizeOfAHugeGridCostsABoundedNumberOfSamples) {
  const MapBounds huge{0, 100000, 0, 100000};  // 10^8 nodes at 10 m
  const FormulaGround plane([](double x, double y) { return 1e-3 * (x + y); });
  const std::vector<Vec2> footprint{{0, 0}, {100000, 0}, {100000, 100000}, {0, 100000}};
  const FootprintGround g = highest_ground_under(footprint, plane, huge, spacing_m);
  EXPECT_EQ(g.where, Vec2(100000, 100000));
  EXPECT_LE(double(plane.calls), 2 * max_footprint_grid_samples);
}

}  // namespace
}  // namespace uavplan
