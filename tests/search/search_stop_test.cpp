// The search core honours a time budget and a stop request (SearchLimits), checked at the
// first expansion: voxel A* (bench-voxel) stops with TimeBudget and is reusable after.
#include <gtest/gtest.h>

#include <atomic>

#include "uavplan/search/voxel_astar.hpp"

namespace uavplan {
namespace {

TEST(SearchStop, VoxelAStarStopsOnATinyTimeBudgetAndOnRequest) {
  const VoxelMap map(40, 40, 40);
  VoxelAStar astar(map);
  SearchLimits no_time;
  no_time.max_seconds = 0.0;
  const auto by_time = astar.solve({0, 0, 0}, {39, 39, 39}, no_time);
  EXPECT_EQ(by_time.status, SearchStatus::TimeBudget);
  EXPECT_LE(by_time.stats.expanded, 1u);

  std::atomic<int> flag{15};
  SearchLimits stopped;
  stopped.stop = StopToken(&flag);
  const auto by_request = astar.solve({0, 0, 0}, {39, 39, 39}, stopped);
  EXPECT_EQ(by_request.status, SearchStatus::TimeBudget);
  EXPECT_LE(by_request.stats.expanded, 1u);

  flag = 0;
  EXPECT_TRUE(astar.solve({0, 0, 0}, {39, 39, 39}, stopped).found());
}

}  // namespace
}  // namespace uavplan
