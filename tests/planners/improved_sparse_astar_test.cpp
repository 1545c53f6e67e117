#include "uavplan/planners/improved_sparse_astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <numbers>

#include "test_worlds.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

using test::World;

constexpr double deg = std::numbers::pi / 180.0;

Vec3 step_from(const Vec3& p, double heading_deg, double length_m, double dz = 0.0) {
  return p + Vec3(length_m * std::cos(heading_deg * deg), length_m * std::sin(heading_deg * deg), dz);
}

TEST(FeaturePoints, KeepEndsAndBendsOnly) {
  // Straight east for 3 legs, then straight north-east for 2: one bend, at index 3.
  std::vector<Vec3> path{{0, 0, 100}};
  for (int k = 0; k < 3; ++k) path.push_back(step_from(path.back(), 0, 1000));
  for (int k = 0; k < 2; ++k) path.push_back(step_from(path.back(), 45, 1000));
  const auto idx = ImprovedSparseAStar::feature_point_indices(path, 0.01);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 3, 5}));
}

TEST(FeaturePoints, AClimbThatStartsOrEndsIsAFeaturePoint) {
  // Straight east all along, but level, then climbing, then level again.
  std::vector<Vec3> path{{0, 0, 100}};
  path.push_back(path.back() + Vec3(1000, 0, 0));
  path.push_back(path.back() + Vec3(1000, 0, 0));
  path.push_back(path.back() + Vec3(1000, 0, 300));
  path.push_back(path.back() + Vec3(1000, 0, 0));
  const auto idx = ImprovedSparseAStar::feature_point_indices(path, 0.01);
  EXPECT_EQ(idx, (std::vector<std::size_t>{0, 2, 3, 4}));
}

TEST(RedundantPoints, AZigZagInOpenSkyCollapsesAndGetsCheaper) {
  World w(test::flat_spec(12'000, 6'000), VehicleLimits{});
  auto pb = w.problem({1000, 3000, 200}, {11000, 3000, 200}, 40'000.0);
  std::vector<Vec3> q{pb.start};
  for (int k = 0; k < 9; ++k) q.push_back(step_from(q.back(), k % 2 == 0 ? 20 : -20, 1064.2));
  q.push_back(pb.goal);
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  const double j_before = w.cost->evaluate(q).total;
  ImprovedSparseAStar::reject_redundant_points(pb, q);
  EXPECT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  EXPECT_LT(w.cost->evaluate(q).total, j_before);
  // What is left is the straight line (collinear points cost nothing to keep).
  EXPECT_NEAR(w.cost->evaluate(q).length_m, 10'000.0, 1e-6);
  EXPECT_EQ(q.front(), pb.start);
  EXPECT_EQ(q.back(), pb.goal);
}

TEST(RedundantPoints, ARemovalThatWouldBreakTheTurnLimitIsRefused) {
  // p0 -> p1 -> p2 -> p3: the turn at p2 is 58.3 deg. Dropping p1 would make it 75 deg,
  // dropping p2 would make the turn at p1 61.9 deg; both lower J, both must be refused.
  World w(test::flat_spec(6'000, 6'000), VehicleLimits{});
  const Vec3 p0(1000, 3000, 200), p1(2000, 3300, 200), p2(3000, 3000, 200);
  const Vec3 p3 = step_from(p2, -75, 1000);
  std::vector<Vec3> q{p0, p1, p2, p3};
  auto pb = w.problem(p0, p3, 20'000.0);
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  ASSERT_FALSE(w.validator->turn_ok(p0, p2, p3));
  ASSERT_FALSE(w.validator->turn_ok(p0, p1, p3));
  ASSERT_LT(w.cost->segment_cost(p0, p2), w.cost->segment_cost(p0, p1) + w.cost->segment_cost(p1, p2));
  ImprovedSparseAStar::reject_redundant_points(pb, q);
  EXPECT_EQ(q, (std::vector<Vec3>{p0, p1, p2, p3}));

  // Control: with the last leg straight on, p1 is dropped.
  const Vec3 straight = step_from(p2, -16.7, 1000);
  std::vector<Vec3> r{p0, p1, p2, straight};
  ImprovedSparseAStar::reject_redundant_points(w.problem(p0, straight, 20'000.0), r);
  EXPECT_LT(r.size(), 4u);
}

TEST(RedundantPoints, ARemovalThroughANoFlyZoneIsRefused) {
  MapSpec spec = test::flat_spec(6'000, 6'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 3000, 3000, 400));
  World w(spec, VehicleLimits{});
  const Vec3 p0(1000, 3000, 200), p1(3000, 4000, 200), p2(5000, 3000, 200);
  std::vector<Vec3> q{p0, p1, p2};
  ImprovedSparseAStar::reject_redundant_points(w.problem(p0, p2, 20'000.0), q);
  EXPECT_EQ(q.size(), 3u);
}

TEST(SecondaryOptimisation, LongLegsAreSubdividedAndFollowTheTerrain) {
  World w(test::flat_spec(10'000, 4'000), VehicleLimits{});
  const Vec3 a(1000, 2000, 500), b(6500, 2000, 500);
  std::vector<Vec3> q{a, b};
  auto pb = w.problem(a, b, 20'000.0);
  ImprovedSparseAStar::secondary_optimisation(pb, q, true, 100.0, 1.0);
  ASSERT_EQ(q.size(), 6u);  // 5.5 km -> 5 pieces of 1.1 km
  EXPECT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  for (std::size_t i = 1; i < q.size(); ++i) EXPECT_GE((q[i] - q[i - 1]).norm(), 1000.0);
  for (std::size_t i = 1; i + 1 < q.size(); ++i) EXPECT_LT(q[i].z(), 500.0);  // lowered
  EXPECT_EQ(q.front(), a);
  EXPECT_EQ(q.back(), b);
}

TEST(SecondaryOptimisation, TerrainFollowingStaysClearOfARidge) {
  MapSpec spec = test::flat_spec(10'000, 4'000);
  spec.peaks.push_back(Peak{"hill", 4000, 2000, 300, 600, 3000});
  World w(spec, VehicleLimits{});
  const Vec3 a(1000, 2000, 500), b(7000, 2000, 500);
  std::vector<Vec3> q{a, b};
  auto pb = w.problem(a, b, 20'000.0);
  ImprovedSparseAStar::secondary_optimisation(pb, q, true, 100.0, 1.0);
  EXPECT_GT(q.size(), 2u);
  EXPECT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
}

TEST(SecondaryOptimisation, TerrainFollowingThatCostsTooMuchStaysOnTheChord) {
  World w(test::flat_spec(10'000, 4'000), VehicleLimits{});
  const Vec3 a(1000, 2000, 500), b(6500, 2000, 500);
  std::vector<Vec3> q{a, b};
  ImprovedSparseAStar::secondary_optimisation(w.problem(a, b, 20'000.0), q, true, 100.0, 0.002);
  ASSERT_EQ(q.size(), 6u);
  for (const auto& p : q) EXPECT_DOUBLE_EQ(p.z(), 500.0);  // lowering would add 2.6% length
}

TEST(SecondaryOptimisation, ALegShorterThanLminIsMergedAway) {
  World w(test::flat_spec(10'000, 4'000), VehicleLimits{});
  const Vec3 a(1000, 2000, 200), b(2000, 2100, 200), c(2300, 2100, 200), d(4000, 2000, 200);
  std::vector<Vec3> q{a, b, c, d};
  auto pb = w.problem(a, d, 20'000.0);
  ASSERT_EQ(w.validator->validate(q, pb.max_range_m).count(ViolationKind::MinLegLength), 1u);
  ImprovedSparseAStar::secondary_optimisation(pb, q, false, 0.0);
  EXPECT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
}

TEST(ImprovedSparseAStar, WithEveryStageOffItIsSparseAStar) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 1500));
  World w(spec, VehicleLimits{});
  const auto pb = w.problem({1000, 4000, 200}, {9000, 4000, 200});
  ImprovedSparseAStarOptions off;
  off.extract_feature_points = off.reject_redundant_points = off.secondary_optimisation = false;
  const auto improved = ImprovedSparseAStar(off).plan(pb, {});
  const auto sparse = SparseAStar().plan(pb, {});
  ASSERT_TRUE(sparse.found());
  EXPECT_EQ(improved.trajectory.points, sparse.trajectory.points);
}

TEST(ImprovedSparseAStar, EachStageKeepsTheDetourFeasibleAndCheaperThanSparse) {
  MapSpec spec = test::flat_spec(10'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 5000, 4000, 1500));
  World w(spec, VehicleLimits{});
  const auto pb = w.problem({1000, 4000, 200}, {9000, 4000, 200});
  const auto sparse = SparseAStar().plan(pb, {});
  ASSERT_TRUE(sparse.feasible()) << sparse.reason;
  ImprovedSparseAStarOptions o;
  o.secondary_optimisation = false;
  o.reject_redundant_points = false;
  o.shortcut = o.relax_waypoints = false;
  const auto a = ImprovedSparseAStar(o).plan(pb, {});
  o.reject_redundant_points = true;
  const auto ab = ImprovedSparseAStar(o).plan(pb, {});
  o.secondary_optimisation = true;
  o.follow_terrain = false;
  const auto abc_chord = ImprovedSparseAStar(o).plan(pb, {});
  o.follow_terrain = true;
  const auto abc = ImprovedSparseAStar(o).plan(pb, {});
  for (const auto* r : {&a, &ab, &abc_chord, &abc}) EXPECT_TRUE(r->feasible());
  EXPECT_LE(a.trajectory.size(), sparse.trajectory.size());
  EXPECT_NEAR(a.cost.total, sparse.cost.total, 1e-6);  // (a) only drops collinear points
  EXPECT_LT(ab.cost.total, sparse.cost.total);
  // Subdividing on the chord changes nothing but the waypoint count ...
  EXPECT_NEAR(abc_chord.cost.total, ab.cost.total, 1e-6);
  EXPECT_GE(abc_chord.trajectory.size(), ab.trajectory.size());
  // ... terrain following may cost a little length, never the gain over sparse A*.
  EXPECT_LT(abc.cost.total, sparse.cost.total);
  // Shortcuts and waypoint relaxation leave the fan's headings: the detour hugs the zone.
  o.shortcut = o.relax_waypoints = true;
  const auto relaxed = ImprovedSparseAStar(o).plan(pb, {});
  EXPECT_TRUE(relaxed.feasible());
  EXPECT_LT(relaxed.cost.total, abc.cost.total);
}

// Both paper scenes from the shipped scenario files. The search runs with 2 l_min steps on
// a coarser duplicate grid than the default so the test stays fast under sanitizers (edges
// longer than l_min are still feasible); the defaults'
// numbers are in docs/results.md (uavplan plan) and bench/planners_bench.cpp.
class PaperScenes : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperScenes, ImprovedIsFeasibleShorterAndCheaperThanSparse) {
  const Scenario sc = load_scenario_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/" + GetParam());
  World w(sc.map, sc.vehicle, sc.cost);
  const auto pb = w.problem(sc.start, sc.goal);
  ImprovedSparseAStarOptions o;
  o.search.step_length_m = 2.0 * sc.vehicle.min_leg_length_m;
  o.search.cell_xy_m = 2.0 * sc.vehicle.min_leg_length_m;
  o.search.cell_z_m = sc.vehicle.min_leg_length_m;
  const auto sparse = SparseAStar(o.search).plan(pb, {});
  const auto improved = ImprovedSparseAStar(o).plan(pb, {});
  ASSERT_EQ(sparse.status, PlanStatus::Success) << sparse.reason;
  ASSERT_EQ(improved.status, PlanStatus::Success) << improved.reason;
  EXPECT_TRUE(sparse.verdict.feasible());
  EXPECT_TRUE(improved.verdict.feasible());
  EXPECT_EQ(improved.stats.nodes_expanded, sparse.stats.nodes_expanded);  // same search
  EXPECT_LT(improved.cost.length_m, sparse.cost.length_m);
  EXPECT_LT(improved.cost.total, sparse.cost.total);
}

INSTANTIATE_TEST_SUITE_P(Scenes, PaperScenes, ::testing::Values("paper-mountain.yaml", "paper-urban.yaml"));

}  // namespace
}  // namespace uavplan
