// Both local replanners honour their time budget and a stop request (StopToken): they
// return promptly, stopped on the clock, and say so (docs/robustness.md).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "local_test_worlds.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"

namespace uavplan {
namespace {

using test::LocalWorld;

std::vector<std::unique_ptr<LocalReplanner>> replanners() {
  std::vector<std::unique_ptr<LocalReplanner>> out;
  out.push_back(std::make_unique<DeLocalReplanner>());
  out.push_back(std::make_unique<SparseAStarLocalReplanner>());
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(LocalStopRequest, EveryReplannerStopsAtOnceOnRequest) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  std::atomic<int> flag{15};
  for (auto& replanner : replanners()) {
    SCOPED_TRACE(std::string(replanner->name()));
    LocalProblem p = w.problem(600.0);
    p.stop = StopToken(&flag);
    const auto t0 = std::chrono::steady_clock::now();
    const LocalResult r = replanner->replan(p);
    EXPECT_LT(seconds_since(t0), 5.0 * UAVPLAN_TEST_TIME_SCALE);
    // Stopped on the clock: DE after its initial population, A* at its first expansion.
    if (replanner->name() == "de") {
      EXPECT_EQ(r.stop_reason, "time budget") << r.reason;
      EXPECT_EQ(r.iterations, 0u);
    } else {
      EXPECT_EQ(r.status, LocalStatus::Budget) << r.reason;
      EXPECT_LE(r.iterations, 1u);
    }
  }
}

TEST(LocalStopRequest, EveryReplannerHonoursATinyTimeBudget) {
  const LocalWorld w(test::tower_world(), test::ceiling_1000());
  for (auto& replanner : replanners()) {
    SCOPED_TRACE(std::string(replanner->name()));
    const auto t0 = std::chrono::steady_clock::now();
    const LocalResult r = replanner->replan(w.problem(1e-6));
    EXPECT_LT(seconds_since(t0), 5.0 * UAVPLAN_TEST_TIME_SCALE);
    if (replanner->name() == "de") {
      EXPECT_EQ(r.stop_reason, "time budget") << r.reason;
    } else {
      EXPECT_EQ(r.status, LocalStatus::Budget) << r.reason;
    }
    EXPECT_FALSE(r.reason.empty());
  }
}

}  // namespace
}  // namespace uavplan
