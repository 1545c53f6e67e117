#include "uavplan/planners/sparse_astar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "test_worlds.hpp"

namespace uavplan {
namespace {

using test::World;

double max_abs_turn(const std::vector<Vec3>& p) {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    worst = std::max(worst, TrajectoryValidator::turn_angle_rad(p[i - 1], p[i], p[i + 1]));
  }
  return worst;
}

double max_z(const std::vector<Vec3>& p) {
  double z = -1e300;
  for (const auto& q : p) z = std::max(z, q.z());
  return z;
}

// The only rule the straight route start -> goal breaks is `kind`.
void expect_direct_route_blocked_only_by(const World& w, const Vec3& a, const Vec3& b, ViolationKind kind) {
  const std::vector<Vec3> direct{a, b};
  const auto report = w.validator->validate(direct, std::nullopt);
  ASSERT_FALSE(report.feasible());
  for (const auto& v : report.violations) EXPECT_EQ(v.kind, kind) << to_string(v.kind);
}

TEST(SparseAStar, FlatWorldGoesStraightToTheGoal) {
  World w(test::flat_spec(10'000, 4'000), VehicleLimits{});
  const Vec3 start(1000, 2000, 200), goal(9000, 2000, 200);
  // The certified direct flight, before any lattice: two waypoints, no expansion.
  const auto direct = SparseAStar().plan(w.problem(start, goal), {});
  ASSERT_EQ(direct.status, PlanStatus::Success) << direct.reason;
  EXPECT_TRUE(direct.verdict.feasible());
  EXPECT_EQ(direct.trajectory.points, (std::vector<Vec3>{start, goal}));
  EXPECT_EQ(direct.stats.nodes_expanded, 0u);
  EXPECT_NE(direct.reason.find("direct flight is certified"), std::string::npos) << direct.reason;
  // The lattice alone finds the same line.
  SparseAStarOptions lattice_only;
  lattice_only.try_direct_flight = false;
  SparseAStar planner(lattice_only);
  const auto r = planner.plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_NEAR(r.cost.length_m, 8000.0, 1.0);
  EXPECT_EQ(r.trajectory.points.front(), start);
  EXPECT_EQ(r.trajectory.points.back(), goal);
  EXPECT_GT(r.stats.nodes_expanded, 0u);
  EXPECT_GE(r.stats.nodes_generated, r.stats.nodes_expanded);
}

TEST(SparseAStar, TerrainChildrenArePrunedSoThePathGoesAroundTheRidge) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  test::add_wall(spec, 5000, 0, 6000, 2000);
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};  // no way over the ridge
  World w(spec, lim);
  const Vec3 start(1000, 2000, 300), goal(9000, 2000, 300);
  expect_direct_route_blocked_only_by(w, start, goal, ViolationKind::Clearance);
  SparseAStar planner;
  const auto r = planner.plan(w.problem(start, goal, 30'000.0), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  double max_y = 0.0;
  for (const auto& p : r.trajectory.points) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 6000.0);  // around the end of the ridge
}

TEST(SparseAStar, NoFlyZoneChildrenArePruned) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 1500));
  World w(spec, VehicleLimits{});
  const Vec3 start(1000, 4000, 200), goal(9000, 4000, 200);
  expect_direct_route_blocked_only_by(w, start, goal, ViolationKind::NoFlyZone);
  SparseAStar planner;
  const auto r = planner.plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_EQ(r.verdict.count(ViolationKind::NoFlyZone), 0u);
  EXPECT_GT(r.cost.length_m, 8000.0);
}

TEST(SparseAStar, CeilingChildrenArePrunedSoThePathGoesAroundInsteadOfOver) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  test::add_wall(spec, 5000, 0, 6000, 500);
  const Vec3 start(1000, 2000, 300), goal(9000, 2000, 300);
  const SparseAStarOptions options;

  World open_sky(spec, VehicleLimits{});
  const auto over = SparseAStar(options).plan(open_sky.problem(start, goal, 30'000.0), {});
  ASSERT_EQ(over.status, PlanStatus::Success) << over.reason;
  ASSERT_GT(max_z(over.trajectory.points), 600.0);  // without a ceiling it climbs over

  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 600.0};
  World capped(spec, lim);
  const auto around = SparseAStar(options).plan(capped.problem(start, goal, 30'000.0), {});
  ASSERT_EQ(around.status, PlanStatus::Success) << around.reason;
  EXPECT_TRUE(around.verdict.feasible());
  EXPECT_LE(max_z(around.trajectory.points), 600.0);
  EXPECT_EQ(around.verdict.count(ViolationKind::Ceiling), 0u);
}

TEST(SparseAStar, RangeBoundPrunesDetoursLongerThanLmax) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 1500));
  World w(spec, VehicleLimits{});
  const Vec3 start(1000, 4000, 200), goal(9000, 4000, 200);
  SparseAStar planner;
  const auto free_range = planner.plan(w.problem(start, goal, 20'000.0), {});
  ASSERT_EQ(free_range.status, PlanStatus::Success) << free_range.reason;
  // The range bound prunes on the waypoint polyline's length (the flown fillets are
  // shorter, so the bound is on the safe side).
  const double detour = polyline_length_m(free_range.trajectory.points);

  // Just enough: the same detour, within the bound.
  const auto enough = planner.plan(w.problem(start, goal, detour + 1.0), {});
  ASSERT_EQ(enough.status, PlanStatus::Success) << enough.reason;
  EXPECT_LE(polyline_length_m(enough.trajectory.points), detour + 1.0);
  EXPECT_LE(enough.cost.length_m, polyline_length_m(enough.trajectory.points));
  EXPECT_TRUE(enough.verdict.feasible());

  // The straight line (8 km) is blocked; no detour fits in 8.5 km.
  const auto too_short = planner.plan(w.problem(start, goal, 8'500.0), {});
  EXPECT_EQ(too_short.status, PlanStatus::NoPath);
  EXPECT_NE(too_short.reason.find("l_max"), std::string::npos) << too_short.reason;
  EXPECT_TRUE(too_short.trajectory.empty());
}

TEST(SparseAStar, EveryTurnAndClimbIsWithinTheEnvelope) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  test::add_wall(spec, 5000, 0, 6000, 2000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 7500, 7500, 1000));
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  const auto r = SparseAStar().plan(w.problem({1000, 2000, 300}, {9000, 2000, 700}, 30'000.0), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_LE(max_abs_turn(r.trajectory.points), lim.max_turn_rad + 1e-9);
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    EXPECT_TRUE(w.validator->climb_ok(r.trajectory.points[i - 1], r.trajectory.points[i]));
  }
}

TEST(SparseAStar, ApproachAndDepartDirectionsLimitTheFirstAndLastTurn) {
  World w(test::flat_spec(10'000, 10'000), VehicleLimits{});
  const Vec3 start(3000, 5000, 200), goal(7000, 5000, 200);
  auto pb = w.problem(start, goal, 30'000.0);
  pb.approach_from = Vec3(4000, 5000, 200);  // arriving westwards, the goal lies east
  pb.depart_to = Vec3(7000, 4000, 200);      // leaving southwards
  const auto r = SparseAStar().plan(pb, {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  const auto& p = r.trajectory.points;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_LE(TrajectoryValidator::turn_angle_rad(*pb.approach_from, p[0], p[1]), w.vehicle.max_turn_rad + 1e-9);
  EXPECT_LE(TrajectoryValidator::turn_angle_rad(p[p.size() - 2], p.back(), *pb.depart_to),
            w.vehicle.max_turn_rad + 1e-9);
  EXPECT_GT(r.cost.length_m, 4000.0 + 1000.0);  // turning round costs a loop
}

TEST(SparseAStar, TinyNodeBudgetStopsWithNodeBudget) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  test::add_wall(spec, 5000, 0, 6000, 2000);
  World w(spec, VehicleLimits{});
  PlannerOptions budget;
  budget.node_budget = 3;
  const auto r = SparseAStar().plan(w.problem({1000, 2000, 300}, {9000, 2000, 300}), budget);
  EXPECT_EQ(r.status, PlanStatus::NodeBudget);
  EXPECT_LE(r.stats.nodes_expanded, 3u);
  EXPECT_FALSE(r.verdict.feasible());  // no trajectory: the verdict says so
}

TEST(SparseAStar, TinyTimeBudgetStopsWithTimeBudget) {
  MapSpec spec = test::flat_spec(20'000, 20'000);
  test::add_wall(spec, 10'000, 0, 16'000, 3000);
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  PlannerOptions budget;
  budget.time_budget_s = 1e-9;
  const auto r = SparseAStar().plan(w.problem({1000, 2000, 300}, {19000, 2000, 300}, 80'000.0), budget);
  EXPECT_EQ(r.status, PlanStatus::TimeBudget);
  EXPECT_NE(r.reason.find("time budget"), std::string::npos);
}

TEST(SparseAStar, GoalWalledInByTerrainFailsFastWithNoPath) {
  MapSpec spec = test::flat_spec(8'000, 8'000);
  for (int k = 0; k < 24; ++k) {  // a ring of peaks around the goal, over the ceiling
    const double a = 2.0 * std::numbers::pi * k / 24.0;
    spec.peaks.push_back(Peak{"ring", 5000 + 1800 * std::cos(a), 4000 + 1800 * std::sin(a), 2000, 350, 350});
  }
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  const Vec3 start(1000, 4000, 300), goal(5000, 4000, 300);
  ASSERT_TRUE(w.validator->point_ok(goal));
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = SparseAStar().plan(w.problem(start, goal), {});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::NoPath) << r.reason;
  EXPECT_FALSE(r.reason.empty());
  EXPECT_LT(s, 5.0);  // a sanity bound only; speed is measured in bench/
}

// A ridge across the whole map under a low ceiling: the only way over is a band of about
// 100 m between the ridge's clearance floor and the ceiling, which the default climb fan
// (0, +-259 and +-500 m per 1 km step) cannot reach from the start's altitude.
struct RidgeUnderLowCeiling {
  MapSpec spec = [] {
    MapSpec s = test::flat_spec(20'000, 6'000);
    test::add_wall(s, 10'000, -1'000, 7'000, 75.0);
    return s;
  }();
  VehicleLimits lim = [] {
    VehicleLimits l;
    l.ceiling = {Ceiling::Reference::AboveDatum, 300.0};
    return l;
  }();
  Vec3 start{2000, 3000, 100};
  Vec3 goal{18'000, 3000, 100};
};

TEST(SparseAStar, AnExhaustedLatticeIsSearchedAgainWithAFinerClimbFanBeforeNoPath) {
  const RidgeUnderLowCeiling ridge;
  const MapSpec& spec = ridge.spec;
  const VehicleLimits& lim = ridge.lim;
  World w(spec, lim);
  const Vec3 start = ridge.start, goal = ridge.goal;
  // The band over the ridge, by the test's own arithmetic on the raw ground: the crest plus
  // the clearance and the tracking tolerance, up to the ceiling less the tolerance.
  double crest = 0.0;
  for (double y = 0.0; y <= 6000.0; y += 50.0) {
    for (double x = 9000.0; x <= 11'000.0; x += 10.0) {
      double h = 0.0;
      for (const Peak& p : spec.peaks) {
        const double u = (x - p.x_m) / p.x_decay_m, v = (y - p.y_m) / p.y_decay_m;
        h += p.height_m * std::exp(-u * u - v * v);
      }
      crest = std::max(crest, h);
    }
  }
  const double band_low = crest + lim.min_clearance_m + lim.tracking_tolerance_m;
  const double band_high = 300.0 - lim.tracking_tolerance_m;
  // The premise: the band is out of reach of the coarse fan (level flight hits the ridge,
  // one 259 m climb overshoots the ceiling) ...
  ASSERT_GT(band_low, start.z());
  ASSERT_LT(band_high, start.z() + 259.0);
  // ... but two 87 m climbs of the finer fan land in it.
  ASSERT_GT(band_high, start.z() + 2 * 87.0);
  ASSERT_LT(band_low, start.z() + 2 * 87.0);

  SparseAStarOptions coarse_only;
  coarse_only.exhausted_retry_climb_branches = 0;
  coarse_only.exhausted_refinement = false;
  const auto coarse = SparseAStar(coarse_only).plan(w.problem(start, goal), {});
  ASSERT_EQ(coarse.status, PlanStatus::NoPath) << coarse.reason;
  EXPECT_EQ(coarse.reason.find("second time"), std::string::npos) << coarse.reason;

  const auto r = SparseAStar().plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_GT(r.stats.nodes_expanded, coarse.stats.nodes_expanded);  // both searches are counted
  // Over the ridge inside the band, by the waypoints themselves.
  bool crossed = false;
  const auto& p = r.trajectory.points;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i - 1].x() < 10'000.0 && p[i].x() >= 10'000.0) {
      crossed = true;
      const double t = (10'000.0 - p[i - 1].x()) / (p[i].x() - p[i - 1].x());
      const double z = p[i - 1].z() + t * (p[i].z() - p[i - 1].z());
      EXPECT_GE(z, band_low - 1e-6);
      EXPECT_LE(z, band_high + 1e-6);
    }
  }
  EXPECT_TRUE(crossed);

  // A goal no lattice reaches: both searches run, and the reason says so.
  MapSpec closed = spec;
  test::add_wall(closed, 15'000, -1'000, 7'000, 400.0);
  World w2(closed, lim);
  const auto none = SparseAStar().plan(w2.problem(start, goal), {});
  EXPECT_EQ(none.status, PlanStatus::NoPath);
  EXPECT_NE(none.reason.find("searches: 7 headings x 5 climbs; 7 headings x 13 climbs"), std::string::npos)
      << none.reason;

  // A budget that runs out in the second search leaves the first one's answer: the coarse
  // lattice was exhausted, and "no path" is what a caller acts on (a hold turns back).
  const auto coarse_closed = SparseAStar(coarse_only).plan(w2.problem(start, goal), {});
  ASSERT_EQ(coarse_closed.status, PlanStatus::NoPath);
  PlannerOptions tight;
  tight.node_budget = coarse_closed.stats.nodes_expanded + 5;
  ASSERT_LT(tight.node_budget, none.stats.nodes_expanded);  // the second search needs more
  const auto cut = SparseAStar().plan(w2.problem(start, goal), tight);
  EXPECT_EQ(cut.status, PlanStatus::NoPath) << cut.reason;
  EXPECT_NE(cut.reason.find("which ran out of budget"), std::string::npos) << cut.reason;
  EXPECT_LE(cut.stats.nodes_expanded, tight.node_budget);
}

// Lazy edge checks queue successors before the validator's checks; the ones the search
// takes must still be checked, so the zone is avoided as by the eager search. Measured
// here with the test's own arithmetic: every sample of every leg stays outside the zone's
// circle grown by the lateral margin.
TEST(SparseAStar, LazyEdgeChecksStillKeepThePathOutOfTheZone) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 1500));
  const VehicleLimits lim;
  World w(spec, lim);
  const Vec3 start(1000, 4000, 200), goal(9000, 4000, 200);
  expect_direct_route_blocked_only_by(w, start, goal, ViolationKind::NoFlyZone);
  SparseAStarOptions lazy;
  lazy.lazy_edge_checks = true;
  const auto r = SparseAStar(lazy).plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  // The lazy search ran: it queued successors inside the zone and refused them when taken.
  EXPECT_GT(r.stats.nodes_refused, 0u);
  const double keep_out = 1500.0 + lim.certified_lateral_margin_m();
  const auto& p = r.trajectory.points;
  ASSERT_GE(p.size(), 3u);  // not the straight line
  for (std::size_t i = 1; i < p.size(); ++i) {
    for (int k = 0; k <= 100; ++k) {
      const Vec3 q = p[i - 1] + (k / 100.0) * (p[i] - p[i - 1]);
      EXPECT_GT(std::hypot(q.x() - 5000.0, q.y() - 4000.0), keep_out - 1e-6) << "leg " << i << ", sample " << k;
    }
  }
  // Same search graph as the eager planner; only the order of work differs, so the cost
  // is the eager one's or a little above (a refused successor can push out a good one).
  const auto eager = SparseAStar().plan(w.problem(start, goal), {});
  ASSERT_EQ(eager.status, PlanStatus::Success) << eager.reason;
  EXPECT_GE(r.cost.total, eager.cost.total * (1.0 - 1e-9));
  EXPECT_LE(r.cost.total, eager.cost.total * 1.05);
  EXPECT_EQ(eager.stats.nodes_refused, 0u);
  // And it found the path itself: had it run dry and handed over to the eager search, its
  // expansions would include every cell it reached on top of the eager search's.
  EXPECT_LT(r.stats.nodes_expanded, eager.stats.nodes_expanded * 3 / 2);
  EXPECT_EQ(r.trajectory.points, SparseAStar(lazy).plan(w.problem(start, goal), {}).trajectory.points);
}

// An exhausted lazy search is followed by the eager one before no path is reported (a
// refused successor may have pushed the only good one out of its cell). Here neither
// finds a path; the expansions show that both ran.
TEST(SparseAStar, AnExhaustedLazySearchIsRunAgainEagerly) {
  const RidgeUnderLowCeiling ridge;
  World w(ridge.spec, ridge.lim);
  const Vec3 start = ridge.start, goal = ridge.goal;
  SparseAStarOptions lazy;
  lazy.lazy_edge_checks = true;
  lazy.exhausted_retry_climb_branches = 0;
  lazy.exhausted_refinement = false;
  const auto r = SparseAStar(lazy).plan(w.problem(start, goal), {});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  SparseAStarOptions eager = lazy;
  eager.lazy_edge_checks = false;
  const auto e = SparseAStar(eager).plan(w.problem(start, goal), {});
  EXPECT_EQ(e.status, PlanStatus::NoPath);
  // Both searches ran and are counted. Exhausted, each expands every cell it can reach
  // once; the lazy one lost a few (830 of the eager one's 850 when written), so without
  // the eager run after it the count would be below the eager one's alone.
  EXPECT_GT(r.stats.nodes_expanded, e.stats.nodes_expanded + e.stats.nodes_expanded / 2);
  // And with the finer fan after both, the path over the ridge is found.
  lazy.exhausted_retry_climb_branches = 13;
  const auto found = SparseAStar(lazy).plan(w.problem(start, goal), {});
  ASSERT_EQ(found.status, PlanStatus::Success) << found.reason;
  EXPECT_TRUE(found.verdict.feasible());
}

// An exhausted lattice whose best partial path ends in reach of the goal is finished by a
// straight leg into it (issue 30 item 1): a goal radius of 1 m no lattice node lands in,
// and nothing else left to retry (the fan already fits its steps, 63 headings, the finer
// climbs off), so only the finish can answer; the zone on the straight line keeps the
// direct flight from answering first.
TEST(SparseAStar, AnExhaustedLatticeFinishesItsBestPartialPathStraightIntoTheGoal) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 800));
  VehicleLimits lim;
  lim.max_yaw_rate_radps = 1.0;  // radius 62.5 m: every turn of the fan fits a 1 km step
  World w(spec, lim);
  const Vec3 start(1000, 4000, 200), goal(9000, 4000, 200);
  expect_direct_route_blocked_only_by(w, start, goal, ViolationKind::NoFlyZone);
  SparseAStarOptions o;
  o.goal_radius_m = 1.0;
  o.heading_branches = 63;
  o.exhausted_retry_climb_branches = 0;
  const auto r = SparseAStar(o).plan(w.problem(start, goal), {});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.reason;
  EXPECT_TRUE(r.verdict.feasible());
  EXPECT_NE(r.reason.find("best partial path"), std::string::npos) << r.reason;
  ASSERT_GE(r.trajectory.points.size(), 3u);
  EXPECT_EQ(r.trajectory.points.back(), goal);
  // Round the zone, by the test's own arithmetic: every sample of every leg outside its
  // circle grown by the lateral margin.
  const double keep_out = 800.0 + lim.certified_lateral_margin_m();
  const auto& p = r.trajectory.points;
  for (std::size_t i = 1; i < p.size(); ++i) {
    for (int k = 0; k <= 100; ++k) {
      const Vec3 q = p[i - 1] + (k / 100.0) * (p[i] - p[i - 1]);
      EXPECT_GT(std::hypot(q.x() - 5000.0, q.y() - 4000.0), keep_out - 1e-6) << "leg " << i << ", sample " << k;
    }
  }
  // Without the refinement the same lattice answers no path.
  o.exhausted_refinement = false;
  EXPECT_EQ(SparseAStar(o).plan(w.problem(start, goal), {}).status, PlanStatus::NoPath);
}

TEST(SparseAStar, InfeasibleStartAndGoalAreReportedWithTheReason) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  spec.no_fly_zones.push_back(test::circle_zone("tower", 8000, 8000, 500));
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  SparseAStar planner;
  const Vec3 ok(1000, 1000, 200);

  auto r = planner.plan(w.problem({2000, 2000, 10}, {5000, 5000, 200}), {});
  EXPECT_EQ(r.status, PlanStatus::StartInfeasible);
  EXPECT_NE(r.reason.find("terrain"), std::string::npos) << r.reason;

  r = planner.plan(w.problem(ok, {8000, 8000, 200}), {});
  EXPECT_EQ(r.status, PlanStatus::GoalInfeasible);
  EXPECT_NE(r.reason.find("no-fly zone 'tower'"), std::string::npos) << r.reason;

  r = planner.plan(w.problem(ok, {5000, 5000, 1500}), {});
  EXPECT_EQ(r.status, PlanStatus::GoalInfeasible);
  EXPECT_NE(r.reason.find("ceiling"), std::string::npos) << r.reason;

  r = planner.plan(w.problem({-500, 1000, 200}, {5000, 5000, 200}), {});
  EXPECT_EQ(r.status, PlanStatus::StartInfeasible);
  EXPECT_NE(r.reason.find("bounds"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.found());

  // Inside the map but 2 m from its edge, under the ceiling: the tracking tolerance (5 m)
  // from the edge is the reason, not the ceiling.
  ASSERT_EQ(lim.tracking_tolerance_m, 5.0);
  r = planner.plan(w.problem({1000, 2, 200}, {5000, 5000, 200}), {});
  EXPECT_EQ(r.status, PlanStatus::StartInfeasible);
  EXPECT_NE(r.reason.find("of the map's edge"), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.find("ceiling"), std::string::npos) << r.reason;
}

TEST(SparseAStar, IsDeterministicAcrossRunsAndInstances) {
  MapSpec spec = test::flat_spec(10'000, 10'000);
  test::add_wall(spec, 5000, 0, 6000, 2000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 7500, 7500, 1000));
  VehicleLimits lim;
  lim.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  World w(spec, lim);
  const auto pb = w.problem({1000, 2000, 300}, {9000, 2000, 700}, 30'000.0);
  SparseAStar a;
  const auto r1 = a.plan(pb, {});
  const auto r2 = a.plan(pb, {});  // warm workspace
  const auto r3 = SparseAStar().plan(pb, {});
  ASSERT_EQ(r1.status, PlanStatus::Success);
  EXPECT_EQ(r1.trajectory.points, r2.trajectory.points);
  EXPECT_EQ(r1.trajectory.points, r3.trajectory.points);
  EXPECT_EQ(r1.stats.nodes_expanded, r3.stats.nodes_expanded);
}

TEST(SparseAStar, RejectsOptionsThatMakeNoSense) {
  SparseAStarOptions even;
  even.heading_branches = 6;
  EXPECT_THROW(SparseAStar{even}, std::invalid_argument);
  SparseAStarOptions zero_step;
  zero_step.step_length_m = 0.0;
  EXPECT_THROW(SparseAStar{zero_step}, std::invalid_argument);
}

}  // namespace
}  // namespace uavplan
