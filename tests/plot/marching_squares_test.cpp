#include "uavplan/plot/marching_squares.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace uavplan::plot {

namespace {

HeightGrid cone(double spacing) {
  HeightGrid g({-1000.0, 1000.0, -1000.0, 1000.0}, spacing);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = 1000.0 - std::hypot(g.node_x_m(i), g.node_y_m(j));
  return g;
}

}  // namespace

TEST(MarchingSquares, ConeIsoLineIsACircleOfTheRightRadius) {
  const auto segments = contour_segments(cone(50.0), 500.0);  // radius 500 m
  ASSERT_GT(segments.size(), 20u);
  for (const auto& s : segments) {
    // Linear interpolation along a cell edge misses the cone's curvature by < 1 m here.
    EXPECT_NEAR(s.a.norm(), 500.0, 1.0);
    EXPECT_NEAR(s.b.norm(), 500.0, 1.0);
    EXPECT_LT((s.a - s.b).norm(), 50.0 * std::sqrt(2.0) + 1e-9);
  }
}

TEST(MarchingSquares, PlaneIsoLineIsExact) {
  HeightGrid g({0.0, 1000.0, 0.0, 1000.0}, 100.0);
  for (std::size_t j = 0; j < g.rows(); ++j)
    for (std::size_t i = 0; i < g.columns(); ++i) g.at(i, j) = g.node_x_m(i) + 2.0 * g.node_y_m(j);
  const auto segments = contour_segments(g, 1234.0);
  ASSERT_FALSE(segments.empty());
  for (const auto& s : segments) {
    EXPECT_NEAR(s.a.x() + 2.0 * s.a.y(), 1234.0, 1e-9);
    EXPECT_NEAR(s.b.x() + 2.0 * s.b.y(), 1234.0, 1e-9);
  }
}

TEST(MarchingSquares, IsoLineIsClosedEveryEndpointSharedByTwoSegments) {
  const auto segments = contour_segments(cone(100.0), 321.0);
  std::vector<Vec2> ends;
  for (const auto& s : segments) {
    ends.push_back(s.a);
    ends.push_back(s.b);
  }
  for (const Vec2& e : ends) {
    int same = 0;
    for (const Vec2& f : ends) same += (e - f).norm() < 1e-9 ? 1 : 0;
    EXPECT_EQ(same, 2);
  }
}

TEST(MarchingSquares, LevelOutsideTheFieldGivesNothing) {
  EXPECT_TRUE(contour_segments(cone(100.0), 5000.0).empty());
  EXPECT_TRUE(contour_segments(cone(100.0), -5000.0).empty());
  HeightGrid flat({0.0, 1000.0, 0.0, 1000.0}, 100.0, 7.0);
  EXPECT_TRUE(contour_segments(flat, 3.0).empty());
}

TEST(MarchingSquares, SaddleCellGivesTwoSeparateSegments) {
  HeightGrid g({0.0, 1.0, 0.0, 1.0}, 1.0);
  g.at(0, 0) = 1.0;
  g.at(1, 1) = 1.0;
  g.at(1, 0) = 0.0;
  g.at(0, 1) = 0.0;
  const auto segments = contour_segments(g, 0.5);
  ASSERT_EQ(segments.size(), 2u);
  for (const auto& s : segments) EXPECT_NEAR((s.a - s.b).norm(), std::sqrt(0.5), 1e-12);
}

}  // namespace uavplan::plot
