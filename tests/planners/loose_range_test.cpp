// ImprovedSparseAStarOptions::loose_range_factor: where the range hid the cheap route from
// the lattice, the second plan at a loosened range finds it, and what is returned fits the
// true range by the test's own length arithmetic; where the range never bound the search,
// nothing changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_worlds.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"

namespace uavplan {
namespace {

using test::World;

struct Box {
  double x0, y0, x1, y1;
  bool contains(const Vec3& p) const { return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1; }
};

NoFlyZone zone_of(const char* name, const Box& b) {
  NoFlyZone z;
  z.name = name;
  z.shape = NoFlyZone::Shape::Polygon;
  z.polygon = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}};
  return z;
}

// A no-fly wall across the way at x = 12 km with a 600 m gap on the straight line, a threat
// in the gap: through the gap is 20 km and dear (J = length + 3 x exposure), round the
// wall's north end about 21 km and cheap, but the lattice's version of that detour is about
// 22 km (measured: it is found from l_max = 22.1 km up).
const Box south_wall{11'800, 0, 12'200, 3'700};
const Box north_wall{11'800, 4'300, 12'200, 7'000};
const Vec3 start{2'000, 4'000, 200};
const Vec3 goal{22'000, 4'000, 200};
constexpr double range_m = 21'500;

World gap_world() {
  MapSpec spec = test::flat_spec(24'000, 14'000);
  spec.no_fly_zones.push_back(zone_of("south wall", south_wall));
  spec.no_fly_zones.push_back(zone_of("north wall", north_wall));
  spec.threats.push_back(Threat{"gap", 12'000, 4'000, 20, 1, 1, 1, 2});
  return World(spec, VehicleLimits{}, CostWeights{1.0, 3.0});
}

ImprovedSparseAStarOptions refined_with_loose_range(double factor) {
  ImprovedSparseAStarOptions o = refined_sparse_astar_options();
  o.loose_range_factor = factor;
  return o;
}

double polyline_length(const std::vector<Vec3>& p) {
  double sum = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    sum += std::hypot(p[i].x() - p[i - 1].x(), p[i].y() - p[i - 1].y(), p[i].z() - p[i - 1].z());
  }
  return sum;
}

TEST(LooseRange, TheDetourTheRangeHidFromTheLatticeIsFoundAndFitsTheTrueRange) {
  const World w = gap_world();
  const PlanningProblem pb = w.problem(start, goal, range_m);
  const PlanResult off = RefinedSparseAStar(refined_with_loose_range(1.0)).plan(pb, {});
  ASSERT_TRUE(off.feasible()) << off.reason;
  EXPECT_GT(off.stats.nodes_range_pruned, 0u);
  const PlanResult on = RefinedSparseAStar().plan(pb, {});
  ASSERT_EQ(on.status, PlanStatus::Success) << on.reason;
  ASSERT_TRUE(on.feasible()) << on.reason;
  EXPECT_GT(on.stats.nodes_range_pruned, 0u);
  EXPECT_EQ(on.reason.rfind("planned again with l_max loosened", 0), 0u) << on.reason;
  EXPECT_LT(on.cost.total, off.cost.total);
  EXPECT_EQ(on.trajectory.points.front(), start);
  EXPECT_EQ(on.trajectory.points.back(), goal);

  // Round the wall's north end, not through the gap.
  double north = 0.0;
  for (const Vec3& p : on.trajectory.points) north = std::max(north, p.y());
  EXPECT_GT(north, north_wall.y1);
  // The range, measured here: the fillets and pitch transitions cut the corners, so what is
  // flown is no longer than the waypoints' legs, and no shorter than its own samples' chords.
  const std::vector<Vec3> flown = on.path.densify(5.0);
  ASSERT_GE(flown.size(), 2u);
  EXPECT_LE(polyline_length(flown), polyline_length(on.trajectory.points) + 1e-6);
  EXPECT_LE(polyline_length(on.trajectory.points), range_m);
  for (const Vec3& p : flown) { ASSERT_FALSE(south_wall.contains(p) || north_wall.contains(p)) << p.transpose(); }
}

TEST(LooseRange, WhereTheRangeNeverBoundTheSearchNothingChanges) {
  const World w = gap_world();
  const PlanningProblem pb = w.problem(start, goal, 40'000.0);
  const PlanResult off = RefinedSparseAStar(refined_with_loose_range(1.0)).plan(pb, {});
  const PlanResult on = RefinedSparseAStar().plan(pb, {});
  ASSERT_TRUE(off.feasible()) << off.reason;
  ASSERT_TRUE(on.feasible()) << on.reason;
  EXPECT_EQ(on.stats.nodes_range_pruned, 0u);
  EXPECT_EQ(on.trajectory.points, off.trajectory.points);
  EXPECT_EQ(on.stats.nodes_expanded, off.stats.nodes_expanded);
  EXPECT_EQ(on.reason, off.reason);
}

TEST(LooseRange, ALoosenedPlanThatDoesNotFitTheTrueRangeLeavesTheFirstPlanAsItWas) {
  // At 20.5 km the loosened lattice (x 1.1: 22.55 km) holds the detour, but relaxed it is
  // still about 21 km: the first plan's answer comes back bit for bit.
  constexpr double tight_m = 20'500;
  const World w = gap_world();
  const PlanningProblem pb = w.problem(start, goal, tight_m);
  const PlanResult off = RefinedSparseAStar(refined_with_loose_range(1.0)).plan(pb, {});
  const PlanResult on = RefinedSparseAStar().plan(pb, {});
  ASSERT_TRUE(off.feasible()) << off.reason;
  ASSERT_TRUE(on.feasible()) << on.reason;
  EXPECT_GT(on.stats.nodes_expanded, off.stats.nodes_expanded);  // the second plan ran
  EXPECT_EQ(on.trajectory.points, off.trajectory.points);
  EXPECT_EQ(on.reason, off.reason);
  EXPECT_LE(polyline_length(on.trajectory.points), tight_m);
}

}  // namespace
}  // namespace uavplan
