#include "uavplan/planners/cost_to_go_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_worlds.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace uavplan {
namespace {

using test::World;

// 20 km x 10 km of flat ground, ceiling 1000 m, and a ridge of 3000 m peaks along
// x = 10 km from y = 0 to y = 7 km: nothing flies over it, so a path from the west half to
// the east half goes round its north end.
World wall_world() {
  MapSpec spec = test::flat_spec(20'000, 10'000);
  test::add_wall(spec, 10'000, 0, 7'000, 3'000);
  VehicleLimits v;
  v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
  return World(spec, v);
}

const Vec3 west{5'000, 2'000, 500};
const Vec3 east{15'000, 2'000, 500};

TEST(CostToGoGrid, BehindARidgeTheBoundSeesTheDetourAndStaysBelowIt) {
  const World w = wall_world();
  const auto pb = w.problem(west, east, 60'000.0);
  CostToGoGrid grid;
  grid.build(pb);
  ASSERT_TRUE(grid.active());
  EXPECT_GT(grid.blocked_cells(), 0u);
  const double h = grid.lower_bound_m(west);
  // Any path crosses x = 10 km north of the last peak's centre (y >= 7 km):
  // at least 2 hypot(5, 5) km = 14.14 km, of which the bound may lose the octile 7.6 %.
  EXPECT_GT(h, 12'500.0);
  // A route that is clear of the ridge (1 km past the last peak's centre, where the peak
  // is 2 m high) is 2 hypot(5, 6) km long: the bound must not exceed it.
  EXPECT_LT(h, 2.0 * std::hypot(5'000.0, 6'000.0));
  // On the goal's side of the ridge nothing is in the way: the straight line.
  EXPECT_NEAR(grid.lower_bound_m({14'000, 2'000, 500}), 1'000.0, 1e-9);
}

TEST(CostToGoGrid, NeverAboveTheLengthOfACertifiedPathFromRandomPoints) {
  const World w = wall_world();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(500, 19'500), y(500, 9'500), z(200, 900);
  int checked = 0;
  SparseAStarOptions no_heuristic;
  no_heuristic.obstacle_aware_heuristic = false;
  SparseAStar planner(no_heuristic);  // the path does not depend on the bound it checks
  while (checked < 10) {
    const Vec3 p(x(rng), y(rng), z(rng));
    if (!w.validator->point_ok(p) || (p - east).norm() < 3'000.0) continue;
    const auto pb = w.problem(p, east, 60'000.0);
    CostToGoGrid grid;
    grid.build(pb);
    ASSERT_TRUE(grid.active());
    const auto r = planner.plan(pb, {});
    ASSERT_TRUE(r.feasible()) << "from (" << p.x() << ", " << p.y() << "): " << r.reason;
    // The certified (flyable) path's length is at least its horizontal length.
    EXPECT_LE(grid.lower_bound_m(p), r.cost.length_m + 1e-6) << "from (" << p.x() << ", " << p.y() << ")";
    ++checked;
  }
}

TEST(CostToGoGrid, SparseAStarFindsTheSameCostWithAndWithoutIt) {
  const World w = wall_world();
  const auto pb = w.problem(west, east, 60'000.0);
  SparseAStarOptions on, off;
  on.obstacle_aware_heuristic = true;
  off.obstacle_aware_heuristic = false;
  const auto with = SparseAStar(on).plan(pb, {});
  const auto without = SparseAStar(off).plan(pb, {});
  ASSERT_TRUE(with.feasible()) << with.reason;
  ASSERT_TRUE(without.feasible()) << without.reason;
  // Both are A* with admissible heuristics on one graph; only which node first claims a
  // duplicate cell may differ (either way). An inadmissible bound would cut the cheap
  // route off and cost more.
  EXPECT_LE(with.cost.total, 1.01 * without.cost.total);
}

TEST(CostToGoGrid, AGoalWalledInIsUnreachableAndTheSearchSaysSo) {
  MapSpec spec = test::flat_spec(20'000, 10'000);
  // A closed square of ridges around the goal at (15, 5) km.
  test::add_wall(spec, 12'000, 2'000, 8'000, 3'000);
  test::add_wall(spec, 18'000, 2'000, 8'000, 3'000);
  for (double x = 12'000; x <= 18'000; x += 250) {
    spec.peaks.push_back(Peak{"wall", x, 2'000, 3'000, 300, 300});
    spec.peaks.push_back(Peak{"wall", x, 8'000, 3'000, 300, 300});
  }
  VehicleLimits v;
  v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
  const World w(spec, v);
  const auto pb = w.problem({3'000, 5'000, 500}, {15'000, 5'000, 500}, 60'000.0);
  CostToGoGrid grid;
  grid.build(pb);
  ASSERT_TRUE(grid.active());
  EXPECT_EQ(grid.lower_bound_m(pb.start), std::numeric_limits<double>::infinity());
  SparseAStarOptions on;
  on.obstacle_aware_heuristic = true;
  EXPECT_EQ(SparseAStar(on).plan(pb, {}).status, PlanStatus::NoPath);
}

TEST(CostToGoGrid, WithoutAnAboveDatumCeilingItStaysOff) {
  MapSpec spec = test::flat_spec(20'000, 10'000);
  test::add_wall(spec, 10'000, 0, 7'000, 3'000);
  const World w(spec, VehicleLimits{});  // no ceiling: the ridge can be overflown
  CostToGoGrid grid;
  grid.build(w.problem(west, east, 60'000.0));
  EXPECT_FALSE(grid.active());
  EXPECT_NEAR(grid.lower_bound_m(west), 10'000.0, 1e-9);
}

}  // namespace
}  // namespace uavplan
