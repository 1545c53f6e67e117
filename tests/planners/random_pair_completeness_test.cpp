// "No path" only after another planner failed too (issue 34, decision 3): two random start /
// goal pairs of the paper mountain (`uavplan bench peers --pairs 300 --seed 2`, pairs 32 and
// 73) where the paper's planner and sparse A* answered no_path after every lattice retry
// while the refined planner's search found a path the validator certifies. Every sparse
// planner must now return a feasible path, and the test judges it with arithmetic of its
// own (the analytic ground and threat field of eqs. 8-11, the ceiling, the map's box, the
// range), never by asking the validator. No OMPL is needed: the pairs are stored here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "independent_judge.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan {
namespace {

struct StoredPair {
  const char* name;
  Vec3 start, goal;
};

// Full precision, as `bench peers --json` wrote them (seed 2, the built-in mountain).
const StoredPair pairs[] = {
    {"seed 2 pair 32",
     {19230.765817423471, 7320.5798913639583, 589.81243962631697},
     {37619.59794475438, 25201.559656632155, 445.34657409497623}},
    {"seed 2 pair 73",
     {43073.48252181022, 14624.150331719651, 256.5683934371928},
     {19910.57935005776, 8590.361687889594, 666.9338808825078}},
};

class RandomPairCompleteness : public testing::TestWithParam<const char*> {};

TEST_P(RandomPairCompleteness, FindsAPathOnThePairsThePaperPlannerLeftUnsolved) {
  Scenario scenario = builtin_paper_mountain();
  // The plan is judged before any pop-up appears: the events are the flight's, not the plan's.
  scenario.events.clear();
  const auto map = shared_planning_map(scenario);
  const TrajectoryValidator validator(*map, scenario.vehicle);
  const CostModel cost(*map, scenario.cost);
  const auto planner = make_global_planner(GetParam());
  for (const StoredPair& pair : pairs) {
    SCOPED_TRACE(pair.name);
    const double range = scenario.vehicle.resolved_max_range_m(pair.start, pair.goal);
    const PlanningProblem problem{*map, scenario.vehicle, validator, cost, pair.start, pair.goal, range};
    const PlanResult r = planner->plan(problem, {});
    ASSERT_TRUE(r.feasible()) << to_string(r.status) << ": " << r.reason;
    ASSERT_EQ(r.trajectory.points.front(), pair.start);
    ASSERT_EQ(r.trajectory.points.back(), pair.goal);

    // What is flown (the fillets and pitch transitions), densified, timed at the cruise speed.
    const std::vector<Vec3> flown = r.path.densify(5.0);
    ASSERT_GE(flown.size(), 2u);
    std::vector<double> t{0.0};
    double length = 0.0;
    for (std::size_t i = 1; i < flown.size(); ++i) {
      length += (flown[i] - flown[i - 1]).norm();
      t.push_back(length / scenario.vehicle.speed_mps);
    }
    const test_support::JudgeReport judged = test_support::judge_independently(scenario, flown, t, range);
    EXPECT_TRUE(judged.safe(0.5)) << judged.describe(0.5);
    // The clearance over the raw ground, measured here: at every sample at least h_min.
    double lowest = std::numeric_limits<double>::infinity();
    for (const Vec3& p : flown) {
      lowest = std::min(lowest, p.z() - test_support::analytic_ground_m(scenario, p.x(), p.y()));
    }
    EXPECT_GE(lowest, scenario.vehicle.min_clearance_m - 0.5) << "lowest clearance over the ground " << lowest;
    EXPECT_LE(length, range + 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, RandomPairCompleteness,
                         testing::Values("sparse-astar", "improved-sparse-astar", "refined-sparse-astar"),
                         [](const testing::TestParamInfo<const char*>& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace uavplan
