#include "uavplan/core/deadline.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>

namespace uavplan {
namespace {

using Clock = std::chrono::steady_clock;

TEST(Deadline, ABudgetInSecondsIsThatMuchLater) {
  const Clock::time_point t0 = Clock::now();
  EXPECT_EQ(deadline_after(t0, 1.5) - t0, std::chrono::milliseconds(1500));
  EXPECT_EQ(deadline_after(t0, 0.0), t0);
  EXPECT_EQ(deadline_after(t0, -2.0), t0);
}

TEST(Deadline, NoFiniteBudgetIsNoLimitNotOneAlreadySpent) {
  // A plain duration_cast of these overflows and can land before t0.
  const Clock::time_point t0 = Clock::now();
  for (const double s :
       {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(), 1e300, 1e12}) {
    EXPECT_EQ(deadline_after(t0, s), Clock::time_point::max()) << s;
  }
}

}  // namespace
}  // namespace uavplan
