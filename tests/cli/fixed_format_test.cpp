// The number format of the commands' text reports (apps/uavplan/fixed_format.hpp).
#include "fixed_format.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace uavplan::cli {
namespace {

TEST(FixedFormat, OrdinaryMagnitudesKeepTheirDecimals) {
  EXPECT_EQ(fixed(6978.14), "6978.1");
  EXPECT_EQ(fixed(-70.0), "-70.0");
  EXPECT_EQ(fixed(0.0), "0.0");
  EXPECT_EQ(fixed(60.0, 2), "60.00");
  EXPECT_EQ(fixed(61.1, 6), "61.100000");
  EXPECT_EQ(fixed(0.04), "0.0");  // rounding, as asked for, not a tiny magnitude
  EXPECT_EQ(fixed(999999999.0), "999999999.0");
}

TEST(FixedFormat, HugeMagnitudesTakeAnExponent) {
  EXPECT_EQ(fixed(1e9), "1e+09");
  EXPECT_EQ(fixed(-2.5e12), "-2.5e+12");
  EXPECT_EQ(fixed(1e308), "1e+308");
  EXPECT_EQ(fixed(std::numeric_limits<double>::max()), "1.79769e+308");
}

TEST(FixedFormat, TinyMagnitudesAreNotPrintedAsZero) {
  EXPECT_EQ(fixed(1e-300), "1e-300");
  EXPECT_EQ(fixed(-2.5e-9, 3), "-2.5e-09");
  EXPECT_EQ(fixed(std::numeric_limits<double>::denorm_min()), "4.94066e-324");
}

TEST(FixedFormat, InfinitiesAndNaN) {
  EXPECT_EQ(fixed(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(fixed(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(fixed(std::numeric_limits<double>::quiet_NaN()), "nan");
}

}  // namespace
}  // namespace uavplan::cli
