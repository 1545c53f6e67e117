// The facade owns what a caller used to assemble by hand: its plan is the planner's on a
// hand-built problem, its check is the validator's, and copies share one map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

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

// A scenario read from text, given a threat grid before the Mission is built: the Mission
// plans on a map with the grid (not the loader's map without it), and the plan goes round
// a high-probability blob that the plan without the grid flies through, measured by this
// test's own blend of the raw values along the flown path.
TEST(Mission, PlansRoundAThreatGridsBlob) {
  const std::string yaml = R"(format_version: 1
name: grid-blob
map:
  bounds: {x_min_m: 0, x_max_m: 4000, y_min_m: 0, y_max_m: 2000}
  resolution_m: 20
  horizontal_unit_m: 100
vehicle: {speed_mps: 20, max_turn_deg: 60, max_climb_deg: 30, min_leg_length_m: 150, min_clearance_m: 40,
          max_range_factor: 1.6, ceiling: {reference: above_datum, value_m: 400}}
cost: {w_length: 1, w_exposure: 20}
start: {x_m: 300, y_m: 1000, z_m: 100}
goal: {x_m: 3700, y_m: 1000, z_m: 100}
)";
  constexpr double spacing = 40.0;
  constexpr std::size_t columns = 101, rows = 51;  // 0..4000 x 0..2000
  std::vector<double> values(columns * rows);
  for (std::size_t j = 0; j < rows; ++j) {
    for (std::size_t i = 0; i < columns; ++i) {
      const double dx = double(i) * spacing - 2000.0, dy = double(j) * spacing - 1000.0;
      values[j * columns + i] = 0.95 * std::exp(-(dx * dx + dy * dy) / (2.0 * 300.0 * 300.0));
    }
  }
  auto own_probability = [&](const Vec3& p) {
    const double u = p.x() / spacing, v = p.y() / spacing;
    if (!(u >= 0 && v >= 0 && u <= double(columns - 1) && v <= double(rows - 1))) return 0.0;
    const std::size_t i = std::min(std::size_t(u), columns - 2), j = std::min(std::size_t(v), rows - 2);
    const double fu = u - double(i), fv = v - double(j);
    auto at = [&](std::size_t ii, std::size_t jj) { return values[jj * columns + ii]; };
    return (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) + (1 - fu) * fv * at(i, j + 1) +
           fu * fv * at(i + 1, j + 1);
  };
  auto highest = [&](const PlanResult& plan) {
    double top = 0.0;
    for (const Vec3& p : plan.path.densify(5.0)) top = std::max(top, own_probability(p));
    return top;
  };

  const Scenario bare = load_scenario_text(yaml, "<grid-blob>");
  Scenario with_grid = bare;
  with_grid.map.threat_grid = std::make_shared<const ThreatGrid>(0.0, 0.0, spacing, columns, rows, values);
  const Mission plain(bare), watched(with_grid);
  ASSERT_NE(watched.map().spec().threat_grid, nullptr);
  const PlanResult straight = plain.plan();
  const PlanResult around = watched.plan();
  ASSERT_TRUE(straight.feasible()) << straight.reason;
  ASSERT_TRUE(around.feasible()) << around.reason;
  EXPECT_GT(highest(straight), 0.9);
  EXPECT_LT(highest(around), 0.33);
  // The cheaper path on the map with the grid, by that map's own J.
  EXPECT_LT(around.cost.total, watched.check(straight.trajectory.points).cost.total);
}

}  // namespace
}  // namespace uavplan
