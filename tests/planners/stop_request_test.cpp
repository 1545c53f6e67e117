// Every global planner honours its budgets and a stop request (StopToken): it returns
// promptly with status TimeBudget (or NodeBudget) and a reason, never hangs and never
// throws (docs/robustness.md).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "test_worlds.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/planners/grid_astar.hpp"
#include "uavplan/planners/planner_factory.hpp"

namespace uavplan {
namespace {

using test::World;

double seconds_of(auto&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

World mountain() {
  MapSpec spec = test::paper_mountain_spec();
  spec.resolution_m = 250.0;
  return World(spec, test::paper_vehicle());
}

TEST(StopRequest, EveryGlobalPlannerStopsAtOnceWithTimeBudgetAndSaysWhy) {
  const World w = mountain();
  std::atomic<int> flag{2};
  for (const std::string& name : global_planner_names()) {
    SCOPED_TRACE(name);
    auto planner = make_global_planner(name);
    PlannerOptions options;
    options.time_budget_s = 600.0;
    options.stop = StopToken(&flag);
    PlanResult r;
    const double s = seconds_of(
        [&] { r = planner->plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), options); });
    EXPECT_EQ(r.status, PlanStatus::TimeBudget) << r.reason;
    EXPECT_NE(r.reason.find("stopped on request"), std::string::npos) << r.reason;
    EXPECT_LT(s, 5.0 * UAVPLAN_TEST_TIME_SCALE);
    // The same planner plans normally once the flag is clear.
    flag = 0;
    const PlanResult again = planner->plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), {});
    EXPECT_EQ(again.status, PlanStatus::Success) << again.reason;
    flag = 2;
  }
}

TEST(StopRequest, EveryGlobalPlannerHonoursATinyTimeAndNodeBudget) {
  const World w = mountain();
  for (const std::string& name : global_planner_names()) {
    SCOPED_TRACE(name);
    auto planner = make_global_planner(name);
    PlannerOptions by_time;
    by_time.time_budget_s = 1e-9;
    const PlanResult t = planner->plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), by_time);
    EXPECT_EQ(t.status, PlanStatus::TimeBudget) << t.reason;
    EXPECT_NE(t.reason.find("time budget"), std::string::npos) << t.reason;
    PlannerOptions by_nodes;
    by_nodes.node_budget = 3;
    const PlanResult n = planner->plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), by_nodes);
    EXPECT_EQ(n.status, PlanStatus::NodeBudget) << n.reason;
    EXPECT_LE(n.stats.nodes_expanded, 3u);
    EXPECT_NE(n.reason.find("node budget"), std::string::npos) << n.reason;
  }
}

TEST(ResourceLimits, GridAStarRefusesATinyCellBeforeScanningTheMap) {
  const World w = mountain();
  GridAStarOptions o;
  o.horizontal_cell_m = 1e-3;  // 1e13 columns x rows: the ground scan alone would never end
  GridAStar planner(o);
  PlanResult r;
  const double s = seconds_of([&] {
    EXPECT_THROW(r = planner.plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), {}), InputError);
  });
  EXPECT_LT(s, 1.0 * UAVPLAN_TEST_TIME_SCALE);
}

TEST(ResourceLimits, DensifyingAPathPastTheBoundIsRefused) {
  // 20 legs of 1e8 m densified every 10 m: 1e6 points each (the per-leg cap), 2e7 in all.
  std::vector<Vec3> waypoints;
  for (int k = 0; k <= 20; ++k) waypoints.emplace_back(1e8 * k, (k % 2) * 1e7, 100.0);
  const FlyablePath path = make_flyable_path(waypoints, TurnRadii{});
  try {
    (void)path.densify(10.0);
    FAIL() << "no error";
  } catch (const InputError& e) { EXPECT_NE(std::string(e.what()).find("points"), std::string::npos) << e.what(); }
  EXPECT_LE(path.densify(1e6).size(), 3000u);  // within the bound
}

}  // namespace
}  // namespace uavplan
