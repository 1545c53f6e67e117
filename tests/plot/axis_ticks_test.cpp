#include "uavplan/plot/axis_ticks.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace uavplan::plot {

TEST(AxisTicks, StepsAreOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 50.0, 8), 5.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 2300.0, 6), 500.0);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 1.0, 5), 0.2);
  EXPECT_DOUBLE_EQ(nice_tick_step(0.0, 30.0, 6), 5.0);
}

TEST(AxisTicks, TicksCoverTheRangeIncludingEnds) {
  const auto ticks = nice_ticks(0.0, 50.0, 8);
  ASSERT_EQ(ticks.size(), 11u);
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 50.0);
  const auto inner = nice_ticks(-3.0, 17.0, 4);
  ASSERT_FALSE(inner.empty());
  EXPECT_GE(inner.front(), -3.0);
  EXPECT_LE(inner.back(), 17.0);
  EXPECT_DOUBLE_EQ(inner.front(), 0.0);
}

TEST(AxisTicks, EmptyOrInvalidRangeGivesNoTicks) {
  EXPECT_TRUE(nice_ticks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(nice_ticks(2.0, 1.0, 5).empty());
  EXPECT_TRUE(nice_ticks(0.0, std::numeric_limits<double>::infinity(), 5).empty());
}

TEST(AxisTicks, LabelsUseJustEnoughDecimals) {
  EXPECT_EQ(format_tick(500.0, 500.0), "500");
  EXPECT_EQ(format_tick(0.4, 0.2), "0.4");
  EXPECT_EQ(format_tick(2.5, 2.5), "2.5");
  EXPECT_EQ(format_tick(0.25, 0.05), "0.25");
  EXPECT_EQ(format_tick(-0.0, 1.0), "0");
}

}  // namespace uavplan::plot
