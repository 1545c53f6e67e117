#include "uavplan/core/sample_quantile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace uavplan {
namespace {

TEST(SampleQuantile, InterpolatedIsTypeSevenWhateverTheOrder) {
  const std::vector<double> v{40.0, 10.0, 30.0, 20.0};  // sorted: 10 20 30 40
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, 0.5), 25.0);  // the middle two's mean
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, 1.0), 40.0);
  // Position q (n - 1) = 0.9 x 3 = 2.7: 30 + 0.7 x (40 - 30).
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, 0.9), 37.0);
  EXPECT_DOUBLE_EQ(interpolated_quantile(std::vector<double>{7.0}, 0.99), 7.0);
}

TEST(SampleQuantile, NearestRankIsAlwaysAValueThatOccurred) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(double(i));  // 1..100, reversed
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 0.5), 50.0);  // rank ceil(50) = 50
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 0.99), 99.0);
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 0.991), 100.0);  // rank ceil(99.1) = 100
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 1.0), 100.0);
  // Of 10, 20, 30, 40 the median is a value (20), not the interpolated 25.
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(std::vector<double>{40.0, 10.0, 30.0, 20.0}, 0.5), 20.0);
}

TEST(SampleQuantile, NoValuesIsNaNAndQIsClampedToTheUnitInterval) {
  EXPECT_TRUE(std::isnan(interpolated_quantile({}, 0.5)));
  EXPECT_TRUE(std::isnan(nearest_rank_quantile({}, 0.5)));
  const std::vector<double> v{1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(interpolated_quantile(v, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(nearest_rank_quantile(v, 2.0), 3.0);
}

}  // namespace
}  // namespace uavplan
