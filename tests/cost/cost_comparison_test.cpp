#include "uavplan/cost/cost_comparison.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace uavplan {
namespace {

TEST(CostComparison, CheaperOnlyBeyondRounding) {
  EXPECT_TRUE(cheaper_beyond_rounding(99.0, 100.0));
  EXPECT_FALSE(cheaper_beyond_rounding(100.0, 100.0));
  EXPECT_FALSE(cheaper_beyond_rounding(100.0 * (1.0 - 1e-10), 100.0));
  EXPECT_TRUE(cheaper_beyond_rounding(100.0 * (1.0 - 1e-8), 100.0));
  EXPECT_FALSE(cheaper_beyond_rounding(101.0, 100.0));
  EXPECT_TRUE(cheaper_beyond_rounding(1e9, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(cheaper_beyond_rounding(std::numeric_limits<double>::quiet_NaN(), 100.0));
  EXPECT_FALSE(cheaper_beyond_rounding(1.0, std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace uavplan
