#include "uavplan/plot/terrain_colour_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace uavplan::plot {

TEST(TerrainColourMap, LowlandIsGreenAndSummitsPale) {
  const TerrainColourMap map(0.0, 2000.0);
  const RgbColour low = map.at(0.0);
  const RgbColour high = map.at(2000.0);
  EXPECT_GT(low.g, low.r);
  EXPECT_GT(low.g, low.b);
  EXPECT_GT(high.r + high.g + high.b, 2.5);
}

TEST(TerrainColourMap, ClampsOutsideTheRangeAndStaysInUnitInterval) {
  const TerrainColourMap map(100.0, 200.0);
  const RgbColour below = map.at(-1e6), at_low = map.at(100.0);
  EXPECT_DOUBLE_EQ(below.r, at_low.r);
  EXPECT_DOUBLE_EQ(below.g, at_low.g);
  for (double h = 0.0; h <= 300.0; h += 7.0) {
    const RgbColour c = map.at(h);
    for (double v : {c.r, c.g, c.b}) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
  }
  const RgbColour nan = map.at(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(nan.r, at_low.r);
}

TEST(TerrainColourMap, DegenerateRangeDoesNotDivideByZero) {
  const TerrainColourMap map(5.0, 5.0);
  const RgbColour c = map.at(5.0);
  EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
}

}  // namespace uavplan::plot
