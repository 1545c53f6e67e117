#include "uavplan/planners/path_relaxation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "test_worlds.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/planners/improved_sparse_astar.hpp"

namespace uavplan {
namespace {

using test::World;

World flat_world_with_ceiling(MapSpec spec) {
  VehicleLimits v;
  v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
  return World(std::move(spec), v);
}

TEST(PathRelaxation, AKinkInOpenSkyIsPulledTowardsTheStraightLine) {
  const World w = flat_world_with_ceiling(test::flat_spec(12'000, 6'000));
  const auto pb = w.problem({1'000, 3'000, 200}, {11'000, 3'000, 200}, 40'000.0);
  std::vector<Vec3> q{pb.start, {6'000, 4'000, 200}, pb.goal};
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  const double before = w.cost->evaluate(q).total;
  const double gain = relax_waypoints(pb, q);
  const double after = w.cost->evaluate(q).total;
  EXPECT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  EXPECT_NEAR(before - after, gain, 1e-6);
  // The kink alone costs 2 hypot(5, 1) km - 10 km = 198 m; nearly all of it is gone.
  EXPECT_LT(after, 10'000.0 + 5.0);
  EXPECT_EQ(q.front(), pb.start);
  EXPECT_EQ(q.back(), pb.goal);
}

TEST(PathRelaxation, ShortcutJoinsAcrossSeveralPointsWhenThatIsFeasible) {
  const World w = flat_world_with_ceiling(test::flat_spec(12'000, 6'000));
  const auto pb = w.problem({1'000, 3'000, 200}, {11'000, 3'000, 200}, 40'000.0);
  std::vector<Vec3> q{pb.start, {3'500, 3'300, 200}, {6'000, 3'000, 200}, {8'500, 2'700, 200}, pb.goal};
  EXPECT_EQ(shortcut_path(pb, q), 3u);
  EXPECT_EQ(q.size(), 2u);
}

// A replan in flight bounds them (src/local/taut_detour.cpp): past the deadline or after a
// stop request neither moves a point; without the bound the same path changes.
TEST(PathRelaxation, NothingMovesPastTheDeadlineOrAfterAStop) {
  const World w = flat_world_with_ceiling(test::flat_spec(12'000, 6'000));
  const auto pb = w.problem({1'000, 3'000, 200}, {11'000, 3'000, 200}, 40'000.0);
  const std::vector<Vec3> kinked{pb.start, {3'500, 3'300, 200}, {6'000, 4'000, 200}, {8'500, 2'700, 200}, pb.goal};
  PathRelaxationOptions late;
  late.deadline = std::chrono::steady_clock::now();
  std::atomic<int> flag{1};
  PathRelaxationOptions stopped;
  stopped.stop = StopToken(&flag);
  for (const PathRelaxationOptions& bound : {late, stopped}) {
    std::vector<Vec3> q = kinked;
    EXPECT_EQ(shortcut_path(pb, q, bound), 0u);
    EXPECT_EQ(relax_waypoints(pb, q, bound), 0.0);
    EXPECT_EQ(q, kinked);
  }
  std::vector<Vec3> free = kinked;
  EXPECT_GT(relax_waypoints(pb, free), 100.0);
  EXPECT_LT(free.size(), kinked.size());
}

TEST(PathRelaxation, TheRelaxedDetourStaysOutOfANoFlyZoneByOwnArithmetic) {
  MapSpec spec = test::flat_spec(12'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 6'000, 4'000, 1'500));
  const World w = flat_world_with_ceiling(spec);
  const auto pb = w.problem({1'000, 4'000, 200}, {11'000, 4'000, 200}, 40'000.0);
  // A wide detour north of the zone.
  std::vector<Vec3> q{pb.start, {3'500, 6'500, 200}, {8'500, 6'500, 200}, pb.goal};
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  const double before = w.cost->evaluate(q).total;
  relax_waypoints(pb, q);
  EXPECT_LT(w.cost->evaluate(q).total, before - 500.0);  // it really moved in
  // Every flown point keeps the zone's radius plus the lateral margin from its centre.
  const double keep = 1'500.0 + w.map->lateral_margin_m();
  for (const PathPiece& piece : w.validator->path_of(q).pieces) {
    for (int k = 0; k <= 200; ++k) {
      const Vec3 p = piece.at(k / 200.0);
      EXPECT_GE(std::hypot(p.x() - 6'000.0, p.y() - 4'000.0), keep - 1e-6);
    }
  }
}

// The search skips a point that found no move until a point its checks read moves. Were
// that skip wrong anywhere, a point would be left with a move that still pays at the
// finest step; so every one of the 26 moves there is tried on the whole path here.
TEST(PathRelaxation, NoPointIsLeftWithAMoveThatPaysAtTheFinestStep) {
  MapSpec spec = test::flat_spec(12'000, 8'000);
  spec.no_fly_zones.push_back(test::circle_zone("zone", 6'000, 3'500, 2'600));
  const World w = flat_world_with_ceiling(spec);
  const auto pb = w.problem({1'000, 3'500, 200}, {11'000, 3'500, 200}, 40'000.0);
  std::vector<Vec3> q{pb.start, {2'300, 5'600, 260}, {4'200, 7'000, 180}, {7'800, 7'000, 240}, {9'700, 5'600, 200},
                      pb.goal};
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  PathRelaxationOptions o;
  o.refinements = 0;
  o.max_passes = 100'000;  // so only the step ends the search
  relax_waypoints(pb, q, o);
  ASSERT_TRUE(w.validator->validate(q, pb.max_range_m).feasible());
  // The search's own end: the shortcut after it removed nothing (no kept point has a new
  // neighbour), and points are left to try.
  ASSERT_EQ(q.size(), 6u);
  const double step = o.min_step_fraction * pb.vehicle.min_leg_length_m;
  const double j = w.cost->evaluate(q).total;
  int tried = 0;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    for (int x = -1; x <= 1; ++x) {
      for (int y = -1; y <= 1; ++y) {
        for (int z = -1; z <= 1; ++z) {
          if (x == 0 && y == 0 && z == 0) continue;
          std::vector<Vec3> moved = q;
          moved[i] += step * Vec3(x, y, z).normalized();
          ++tried;
          if (!w.validator->validate(moved, pb.max_range_m).feasible()) continue;
          EXPECT_GE(w.cost->evaluate(moved).total, j - 1e-6) << "point " << i << " move " << x << y << z;
        }
      }
    }
  }
  EXPECT_EQ(tried, 26 * static_cast<int>(q.size() - 2));
}

// Seeded worlds of towers, zones and a ridge, flown by a vehicle whose wide fillets fill
// its short legs' halves, so that corners refuse moves often: the search that remembers
// its refusals must end on exactly the points of the one that checks every move again.
TEST(PathRelaxation, RememberingRefusalsGivesThePathOfCheckingEveryMoveAgain) {
  int compared = 0, moved = 0;
  for (unsigned seed = 1; seed <= 16; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(3'000, 9'000), y(1'500, 6'500), r(300, 700);
    MapSpec spec = test::flat_spec(12'000, 8'000);
    for (int k = 0; k < 3; ++k) spec.no_fly_zones.push_back(test::circle_zone("zone", x(rng), y(rng), r(rng)));
    for (int k = 0; k < 6; ++k) {
      const double cx = x(rng), cy = y(rng), h = r(rng);
      spec.buildings.push_back(Building{
          "tower", {{cx - 150, cy - 150}, {cx + 150, cy - 150}, {cx + 150, cy + 150}, {cx - 150, cy + 150}}, h});
    }
    test::add_wall(spec, x(rng), 500, 3'000, 450);
    spec.horizontal_unit_m = 1000.0;
    spec.threats.push_back({"radar", x(rng), y(rng), 150, 1, 1, 1, 1});  // moves may trade length for exposure
    VehicleLimits v;
    v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
    v.min_leg_length_m = 600.0;
    v.max_turn_rad = 40.0 * std::numbers::pi / 180.0;
    v.max_yaw_rate_radps = 0.03;
    v.max_climb_rad = 12.0 * std::numbers::pi / 180.0;
    const World w(spec, v);
    // Both ways: a refusal the point behind lifts is one the point ahead lifts on the way back.
    const Vec3 west{1'000, 4'000, 200}, east{11'000, 4'000, 200};
    const auto pb = seed % 2 == 1 ? w.problem(west, east, 40'000.0) : w.problem(east, west, 40'000.0);
    ImprovedSparseAStarOptions plain;
    plain.shortcut = plain.relax_waypoints = false;
    const auto planned = ImprovedSparseAStar(plain).plan(pb, {});
    if (!planned.feasible()) continue;
    std::vector<Vec3> remembering = planned.trajectory.points, checking = remembering;
    // Half the worlds with a range a hair over the planned length, so that the range, which
    // is never remembered, refuses moves too.
    PlanningProblem relaxed = pb;
    if (seed % 4 < 2) relaxed.max_range_m = polyline_length_m(planned.trajectory.points) + 20.0;
    PathRelaxationOptions o;
    const double gain = relax_waypoints(relaxed, remembering, o);
    o.remember_refusals = false;
    relax_waypoints(relaxed, checking, o);
    EXPECT_EQ(remembering, checking) << "seed " << seed;
    ++compared;
    moved += gain > 1.0 ? 1 : 0;
  }
  EXPECT_GE(compared, 6);
  EXPECT_GE(moved, 6);  // the relaxation had work to do
}

// The paper mountain without threats: improved sparse A* with and without the new stage,
// and every constraint of the result re-derived here from the geometry and the map alone.
TEST(PathRelaxation, ThePostOptimisedMountainPathKeepsEveryConstraintByOwnArithmetic) {
  World w(test::paper_mountain_spec(), test::paper_vehicle());
  const auto pb = w.problem(test::paper_mountain_start, test::paper_mountain_goal);
  ImprovedSparseAStarOptions off;
  off.shortcut = off.relax_waypoints = false;
  const auto plain = ImprovedSparseAStar(off).plan(pb, {});
  ImprovedSparseAStarOptions on;
  on.shortcut = on.relax_waypoints = true;
  on.search.obstacle_aware_heuristic = true;
  const auto relaxed = ImprovedSparseAStar(on).plan(pb, {});
  ASSERT_TRUE(plain.feasible()) << plain.reason;
  ASSERT_TRUE(relaxed.feasible()) << relaxed.reason;
  EXPECT_LT(relaxed.cost.total, plain.cost.total);

  const VehicleLimits& v = w.vehicle;
  const auto& q = relaxed.trajectory.points;
  ASSERT_GE(q.size(), 2u);
  EXPECT_EQ(q.front(), pb.start);
  EXPECT_EQ(q.back(), pb.goal);
  double length = 0.0;
  for (std::size_t i = 1; i < q.size(); ++i) {
    const Vec3 d = q[i] - q[i - 1];
    const double horizontal_m = std::hypot(d.x(), d.y());
    length += d.norm();
    if (i + 1 < q.size()) {
      EXPECT_GE(d.norm(), v.min_leg_length_m - 1e-6) << "leg " << i;  // eq. 3
    }
    EXPECT_LE(std::atan2(std::abs(d.z()), horizontal_m), v.max_climb_rad + 1e-9) << "leg " << i;  // eq. 7
    if (i + 1 < q.size()) {                                                                       // eq. 6 at q[i]
      const Vec3 e = q[i + 1] - q[i];
      double turn = std::abs(std::atan2(e.y(), e.x()) - std::atan2(d.y(), d.x()));
      if (turn > std::numbers::pi) turn = 2 * std::numbers::pi - turn;
      EXPECT_LE(turn, v.max_turn_rad + 1e-9) << "corner " << i;
    }
  }
  EXPECT_LE(length, pb.max_range_m + 1e-6);  // eq. 4
  // Eq. 5 with the lateral margin and the ceiling, on what is flown, every 10 m.
  for (const PathPiece& piece : relaxed.path.pieces) {
    const int samples = std::max(2, static_cast<int>(piece.length_m() / 10.0));
    for (int k = 0; k <= samples; ++k) {
      const Vec3 p = piece.at(double(k) / samples);
      EXPECT_GE(p.z() - w.map->obstacle_height_m(p.x(), p.y()), v.min_clearance_m - 1e-6);
      EXPECT_GE(p.z() - w.map->clearance_floor_m(p.x(), p.y()), v.min_clearance_m - 1e-6);
      EXPECT_LE(p.z(), v.ceiling.value_m + 1e-6);
    }
  }
}

}  // namespace
}  // namespace uavplan
