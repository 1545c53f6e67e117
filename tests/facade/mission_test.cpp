// The facade owns what a caller used to assemble by hand: its plan is the planner's on a
// hand-built problem, its check is the validator's, and copies share one map.
#include <gtest/gtest.h>

#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/uavplan.hpp"

namespace uavplan {
namespace {

const std::string scenarios = std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/";

TEST(Mission, PlansWhatAHandBuiltProblemPlansToTheLastDigit) {
  const Scenario scenario = load_scenario_file(scenarios + "paper-urban.yaml");
  const EquivalentDigitalMap map(scenario.map, scenario.vehicle.certified_lateral_margin_m());
  const TrajectoryValidator validator(map, scenario.vehicle);
  const CostModel cost(map, scenario.cost);
  const PlanningProblem by_hand{map,
                                scenario.vehicle,
                                validator,
                                cost,
                                scenario.start,
                                scenario.goal,
                                scenario.vehicle.resolved_max_range_m(scenario.start, scenario.goal)};
  ImprovedSparseAStar planner;
  const PlanResult expected = planner.plan(by_hand, {});
  ASSERT_TRUE(expected.feasible());

  const Mission mission = Mission::from_file(scenarios + "paper-urban.yaml");
  const PlanResult got = mission.plan();
  ASSERT_TRUE(got.feasible());
  EXPECT_EQ(got.trajectory.points, expected.trajectory.points);
  EXPECT_EQ(got.cost.total, expected.cost.total);
  // The built-in copy of the file is the file.
  const PlanResult builtin = Mission::builtin("paper-urban").plan();
  EXPECT_EQ(builtin.trajectory.points, expected.trajectory.points);
}

TEST(Mission, CopiesShareOneMapAndTheValidatorJudgesOnIt) {
  const Mission a = Mission::builtin("paper-mountain");
  const Mission b = a;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the test
  EXPECT_EQ(&a.map(), &b.map());
  EXPECT_EQ(&a.validator().map(), static_cast<const MapQuery*>(&a.map()));
  EXPECT_EQ(a.map().lateral_margin_m(), a.scenario().vehicle.certified_lateral_margin_m());
}

TEST(Mission, ChecksAPlanAsTheValidatorDoesAndAFlownTrackWithTheBareLimits) {
  const Mission mission = Mission::builtin("paper-urban");
  const PlanResult plan = mission.plan();
  ASSERT_TRUE(plan.feasible());
  const CheckResult ok = mission.check(plan.trajectory.points);
  EXPECT_TRUE(ok.verdict.feasible());
  EXPECT_EQ(ok.cost.total, plan.cost.total);
  // A straight line from start to goal at the start's height crosses towers of 190-300 m
  // (scenarios/paper-urban.yaml) at 60-100 m: the verdict says where.
  const std::vector<Vec3> straight{mission.scenario().start, mission.scenario().goal};
  const CheckResult bad = mission.check(straight);
  ASSERT_FALSE(bad.verdict.feasible());
  EXPECT_GT(bad.verdict.count(ViolationKind::Clearance) + bad.verdict.count(ViolationKind::LateralClearance), 0u);

  const MissionRun run = mission.fly(plan, {});
  ASSERT_TRUE(run.flight.has_value());
  CheckRequest flown;
  flown.model = PathModel::Polyline;
  const CheckResult track = mission.check(run.flight->flown.points, flown);
  // The simulator judged the same track with the same rules (the events' zone counted
  // from its appearance, here fused from the start with_events would be stricter).
  EXPECT_EQ(track.verdict.feasible(), run.flight->flown_verdict.feasible());
  EXPECT_EQ(track.verdict.count(ViolationKind::MinLegLength), 0u);
}

TEST(Mission, RefusesBadRequestsByName) {
  const Mission mission = Mission::builtin("paper-urban");
  try {
    (void)mission.plan(PlanRequest{"no-such-planner", {}, {}, {}, {}});
    FAIL() << "an unknown planner was accepted";
  } catch (const InputError& e) { EXPECT_EQ(e.field(), "planner"); }
  CheckRequest times_for_a_plan;
  times_for_a_plan.times_s = {0.0, 1.0};
  EXPECT_THROW(
      (void)mission.check(std::vector<Vec3>{mission.scenario().start, mission.scenario().goal}, times_for_a_plan),
      InputError);
  EXPECT_THROW((void)Mission::builtin("paper-moon"), InputError);
}

}  // namespace
}  // namespace uavplan
