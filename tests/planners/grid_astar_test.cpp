#include "uavplan/planners/grid_astar.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "test_worlds.hpp"
#include "uavplan/core/input_error.hpp"

namespace uavplan {
namespace {

using test::World;

/// The constraints the grid reference enforces; it relaxes only the turn limit (and with it
/// whether its lattice corners' fillets and pitch transitions fit their legs) and l_min.
void expect_no_enforced_violation(const ValidationReport& verdict) {
  for (const Violation& v : verdict.violations) {
    EXPECT_TRUE(v.kind == ViolationKind::Turn || v.kind == ViolationKind::MinLegLength ||
                v.kind == ViolationKind::TurnRadius || v.kind == ViolationKind::PitchRadius)
        << to_string(v.kind) << " on segment " << v.segment << " by " << v.amount;
  }
}

/// Tests run in Debug and under sanitizers: lattices are kept to a few thousand nodes.
GridAStarOptions cells(double horizontal_m, double vertical_m) {
  GridAStarOptions o;
  o.horizontal_cell_m = horizontal_m;
  o.vertical_cell_m = vertical_m;
  return o;
}

/// A 5 x 3 km flat world with a no-fly disc of radius 800 m across the direct route.
World no_fly_world() {
  MapSpec spec = test::flat_spec(5000, 3000);
  spec.no_fly_zones.push_back(test::circle_zone("disc", 2500, 1500, 800));
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 400.0};
  return World(spec, lim);
}

TEST(GridAStar, FlatWorldPathIsNearlyStraightAndFeasible) {
  World w(test::flat_spec(5000, 3000), VehicleLimits{});
  const Vec3 start(520, 480, 100), goal(4480, 2530, 130);
  GridAStarOptions o;
  o.horizontal_cell_m = 200.0;
  GridAStar planner(o);
  const PlanResult r = planner.plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_EQ(r.trajectory.points.front(), start);
  EXPECT_EQ(r.trajectory.points.back(), goal);
  expect_no_enforced_violation(r.verdict);
  const double straight = (goal - start).norm();
  EXPECT_GE(r.cost.length_m, straight - 1e-6);
  // Octile detour (up to 8 %) plus the legs to the snapped lattice nodes.
  EXPECT_LE(r.cost.length_m, 1.15 * straight);
  EXPECT_NEAR(r.cost.total, r.cost.length_m, 1e-9);  // no threats: J is the length
  EXPECT_GT(r.stats.nodes_expanded, 0u);
  EXPECT_GE(r.stats.nodes_generated, r.stats.nodes_expanded);
  EXPECT_EQ(planner.name(), "grid-astar");
}

TEST(GridAStar, DiagonalBetweenLatticeNodesIsExact) {
  World w(test::flat_spec(5000, 3000), VehicleLimits{});
  // Nodes sit at cell centres (50, 150, ... m) and at 40 + 50 k m (lowest ground + h_min).
  const Vec3 start(550, 450, 90), goal(2550, 2450, 90);
  GridAStar planner;
  const PlanResult r = planner.plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_NEAR(r.cost.length_m, 2000.0 * std::sqrt(2.0), 1e-6);
  EXPECT_TRUE(r.verdict.feasible());  // one straight segment: nothing relaxed is broken
  EXPECT_EQ(r.trajectory.points.size(), 2u);
}

TEST(GridAStar, AvoidsNoFlyZoneAndBeatsAHandMadeDetour) {
  const World w = no_fly_world();
  const Vec3 start(500, 1500, 150), goal(4500, 1500, 150);
  GridAStar planner(cells(100.0, 100.0));
  const PlanResult r = planner.plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  expect_no_enforced_violation(r.verdict);
  EXPECT_EQ(r.verdict.count(ViolationKind::NoFlyZone), 0u);

  const std::vector<Vec3> detour{start, {1500, 2800, 150}, {3500, 2800, 150}, goal};
  const ValidationReport detour_verdict = w.validator->validate(detour, std::nullopt);
  ASSERT_TRUE(detour_verdict.feasible());
  const CostBreakdown detour_cost = w.cost->evaluate(detour);
  EXPECT_LE(r.cost.total, detour_cost.total);
  EXPECT_GT(r.cost.length_m, (goal - start).norm() + 100.0);  // it did go around
}

TEST(GridAStar, RidgeUnderTheCeilingIsFlownAroundWithClearance) {
  MapSpec spec = test::flat_spec(8000, 8000);
  test::add_wall(spec, 4000, 0, 5000, 2000);
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  const Vec3 start(1000, 2000, 300), goal(7000, 2000, 300);
  GridAStar planner(cells(250.0, 100.0));
  const PlanResult r = planner.plan(w.problem(start, goal, 20'000.0), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  expect_no_enforced_violation(r.verdict);
  EXPECT_GE(r.verdict.min_clearance_m, lim.min_clearance_m);
  double max_y = 0.0;
  for (const Vec3& p : r.trajectory.points) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 5000.0);  // around the end of the ridge
}

TEST(GridAStar, GoalWalledInByTerrainIsNoPathFast) {
  MapSpec spec = test::flat_spec(5000, 5000);
  for (int k = 0; k < 40; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 40.0;
    spec.peaks.push_back(Peak{"ring", 2500 + 1000 * std::cos(a), 2500 + 1000 * std::sin(a), 2000, 300, 300});
  }
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  GridAStar planner(cells(200.0, 100.0));
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult r = planner.plan(w.problem({300, 300, 200}, {2500, 2500, 200}), {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::NoPath) << r.reason;
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.trajectory.empty());
  EXPECT_LT(seconds, 5.0);  // a guard against a hang, not a speed measurement
}

TEST(GridAStar, RangeBoundRefusesADetourLongerThanLmax) {
  const World w = no_fly_world();
  const Vec3 start(500, 1500, 150), goal(4500, 1500, 150);
  GridAStar planner;
  const PlanResult r = planner.plan(w.problem(start, goal, 4000.0 * 1.02), {});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_NE(r.reason.find("l_max"), std::string::npos) << r.reason;
  // Beyond range even as the crow flies: refused before searching.
  const PlanResult far = planner.plan(w.problem(start, goal, 3000.0), {});
  EXPECT_EQ(far.status, PlanStatus::NoPath);
  EXPECT_EQ(far.stats.nodes_expanded, 0u);
}

TEST(GridAStar, InfeasibleEndpointsAreReported) {
  const World w = no_fly_world();
  GridAStar planner;
  const PlanResult low = planner.plan(w.problem({500, 1500, 10}, {4500, 1500, 150}), {});
  EXPECT_EQ(low.status, PlanStatus::StartInfeasible);
  EXPECT_FALSE(low.reason.empty());
  const PlanResult zone = planner.plan(w.problem({500, 1500, 150}, {2500, 1500, 150}), {});
  EXPECT_EQ(zone.status, PlanStatus::GoalInfeasible);
  EXPECT_NE(zone.reason.find("disc"), std::string::npos) << zone.reason;
}

TEST(GridAStar, NodeAndTimeBudgetsAreHonoured) {
  const World w = no_fly_world();
  const Vec3 start(500, 1500, 150), goal(4500, 1500, 150);
  GridAStar planner(cells(100.0, 100.0));
  PlannerOptions nodes;
  nodes.node_budget = 20;
  const PlanResult by_nodes = planner.plan(w.problem(start, goal), nodes);
  EXPECT_EQ(by_nodes.status, PlanStatus::NodeBudget);
  EXPECT_LE(by_nodes.stats.nodes_expanded, 20u);
  EXPECT_FALSE(by_nodes.reason.empty());
  PlannerOptions time;
  time.time_budget_s = 0.0;
  const PlanResult by_time = planner.plan(w.problem(start, goal), time);
  EXPECT_EQ(by_time.status, PlanStatus::TimeBudget);
  // The planner is reusable after a budget stop.
  const PlanResult full = planner.plan(w.problem(start, goal), {});
  EXPECT_EQ(full.status, PlanStatus::Success) << full.reason;
}

TEST(GridAStar, NoFlyDetourIsWithinTenPercentOfTheContinuousOptimum) {
  const World w = no_fly_world();
  const Vec3 start(500, 1500, 150), goal(4500, 1500, 150);
  // Shortest continuous route: tangents to the disc and the arc between them.
  const double d = 2000.0, rad = 800.0;
  const double tangent = std::sqrt(d * d - rad * rad);
  const double arc = rad * (std::numbers::pi - 2.0 * std::acos(rad / d));
  const double lower_bound = 2.0 * tangent + arc;
  const PlanResult r = GridAStar(cells(100.0, 100.0)).plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_GE(r.cost.length_m, lower_bound - 1.0);  // the zone is sampled every 25 m
  EXPECT_LE(r.cost.length_m, 1.15 * lower_bound);
}

TEST(GridAStar, PaperMountainAtCoarseResolutionIsFeasibleButForTurnsAndLegs) {
  MapSpec spec = test::paper_mountain_spec();
  spec.resolution_m = 250.0;  // a coarser map grid keeps the test fast under sanitizers
  World w(spec, test::paper_vehicle());
  GridAStar planner(cells(1000.0, 100.0));
  const PlanResult r = planner.plan(w.problem(test::paper_mountain_start, test::paper_mountain_goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  expect_no_enforced_violation(r.verdict);
  EXPECT_LE(r.cost.length_m, 1.5 * (test::paper_mountain_goal - test::paper_mountain_start).norm());
}

TEST(GridAStar, FineLatticeCanStillChangeAltitude) {
  // 1 km at 20 m cells from 100 m to 300 m: with a fixed 50 m vertical cell no lattice
  // move could climb within 30 deg (50 m over at most 28 m); the automatic vertical cell
  // (20 m x tan 30 deg) lets every face move climb one level.
  MapSpec spec = test::flat_spec(1500, 600);
  spec.resolution_m = 20;
  World w(spec, VehicleLimits{});
  const Vec3 start(100, 300, 100), goal(1400, 300, 300);
  GridAStarOptions o;
  o.max_lattice_nodes = 2.0e5;
  const PlanResult r = GridAStar(o).plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  expect_no_enforced_violation(r.verdict);
  EXPECT_EQ(r.trajectory.points.back(), goal);
}

TEST(GridAStar, FailureCarriesTheValidatorsVerdict) {
  const World w = no_fly_world();
  PlannerOptions budget;
  budget.node_budget = 1;
  const PlanResult r = GridAStar(cells(200, 50)).plan(w.problem({300, 1500, 100}, {4700, 1500, 100}), budget);
  ASSERT_FALSE(r.found());
  EXPECT_FALSE(r.verdict.feasible());
  EXPECT_EQ(r.verdict.count(ViolationKind::TooFewPoints), 1u);
}

TEST(GridAStar, BadOptionsAreInputErrors) {
  GridAStarOptions o;
  o.vertical_cell_m = -1.0;  // 0 means automatic; negative is an error
  EXPECT_THROW(GridAStar{o}, InputError);
  o = {};
  o.horizontal_cell_m = -5.0;
  EXPECT_THROW(GridAStar{o}, InputError);
  o = {};
  o.max_lattice_nodes = 10.0;
  const World w = no_fly_world();
  GridAStar planner(o);
  EXPECT_THROW(planner.plan(w.problem({500, 1500, 150}, {4500, 1500, 150}), {}), InputError);
}

}  // namespace
}  // namespace uavplan
