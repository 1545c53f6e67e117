// "No path" only when there is none (issue 30 item 1): whenever the test has built a path
// that the validator certifies (the witness), every sparse planner must find a feasible
// path too. The worlds are seeded and random: a no-fly zone on the straight line with the
// witness round it, or a ridge under the ceiling with the witness through a gap, and a
// vehicle whose legs, turn limit and turn radius are drawn too (short legs with wide turn
// limits and slow turn rates are the lattices' hard case: P1 of the safety findings).
// The findings' own files P1 and P2 are planned as well.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "test_worlds.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan {
namespace {

#ifdef UAVPLAN_SANITIZED
constexpr int worlds = 4;
#else
constexpr int worlds = 30;
#endif

constexpr double deg = std::numbers::pi / 180.0;
const char* const planners[] = {"sparse-astar", "improved-sparse-astar", "refined-sparse-astar"};

struct WitnessWorld {
  MapSpec spec;
  VehicleLimits vehicle;
  std::vector<Vec3> witness;  // start .. goal
  std::string what;
};

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

VehicleLimits draw_vehicle(std::mt19937_64& rng) {
  VehicleLimits v;
  // Legs mostly shorter than the fillets of the fan's turns need: the lattices' hard case.
  v.speed_mps = uniform(rng, 20.0, 60.0);
  v.min_leg_length_m = uniform(rng, 50.0, 600.0);
  v.max_turn_rad = uniform(rng, 15.0, 120.0) * deg;
  v.max_yaw_rate_radps = uniform(rng, 0.05, 0.3);
  v.max_pitch_rate_radps = uniform(rng, 0.05, 0.3);
  v.ceiling = {Ceiling::Reference::AboveDatum, 1000.0};
  return v;
}

/// A zone on the straight line; the witness turns once beside it.
WitnessWorld zone_world(std::mt19937_64& rng) {
  WitnessWorld w;
  const double width = uniform(rng, 12'000.0, 24'000.0), depth = uniform(rng, 10'000.0, 20'000.0);
  w.spec = test::flat_spec(width, depth);
  w.vehicle = draw_vehicle(rng);
  const Vec3 start(uniform(rng, 1000, 3000), uniform(rng, 2000, depth - 2000), uniform(rng, 150, 600));
  const Vec3 goal(width - uniform(rng, 1000, 3000), uniform(rng, 2000, depth - 2000), uniform(rng, 150, 600));
  const Vec3 mid = 0.5 * (start + goal);
  const Vec2 along = (horizontal(goal) - horizontal(start)).normalized();
  const Vec2 side(-along.y(), along.x());
  const double offset = uniform(rng, 1500.0, 3500.0) * (uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0);
  Vec3 via = mid;
  via.x() += offset * side.x();
  via.y() += offset * side.y();
  via.x() = std::clamp(via.x(), 300.0, width - 300.0);
  via.y() = std::clamp(via.y(), 300.0, depth - 300.0);
  // The zone reaches at most half-way from the line to the witness's corner.
  const double radius = uniform(rng, 0.2, 0.45) * std::abs(offset);
  w.spec.no_fly_zones.push_back(test::circle_zone("block", mid.x(), mid.y(), radius));
  w.witness = {start, via, goal};
  w.what =
      "zone r " + std::to_string(int(radius)) + " m on the line, witness " + std::to_string(int(offset)) + " m aside";
  return w;
}

/// A ridge across the map above the ceiling, with a gap; the witness flies through it.
WitnessWorld ridge_world(std::mt19937_64& rng) {
  WitnessWorld w;
  const double width = uniform(rng, 14'000.0, 24'000.0), depth = uniform(rng, 12'000.0, 20'000.0);
  w.spec = test::flat_spec(width, depth);
  w.vehicle = draw_vehicle(rng);
  const double ridge_x = uniform(rng, 0.4, 0.6) * width;
  const double gap_y = uniform(rng, 3000.0, depth - 3000.0);
  const double gap = uniform(rng, 1500.0, 2500.0);
  test::add_wall(w.spec, ridge_x, -1000.0, gap_y - gap / 2, 2000.0);
  test::add_wall(w.spec, ridge_x, gap_y + gap / 2, depth + 1000.0, 2000.0);
  const Vec3 start(uniform(rng, 1000, 3000), uniform(rng, 1000, depth - 1000), uniform(rng, 200, 500));
  const Vec3 goal(width - uniform(rng, 1000, 3000), uniform(rng, 1000, depth - 1000), uniform(rng, 200, 500));
  // The witness crosses the ridge square to it in the gap's middle.
  w.witness = {start, Vec3(ridge_x - 1200.0, gap_y, 350.0), Vec3(ridge_x + 1200.0, gap_y, 350.0), goal};
  w.what = "ridge at x " + std::to_string(int(ridge_x)) + " m, gap " + std::to_string(int(gap)) + " m at y " +
           std::to_string(int(gap_y)) + " m";
  return w;
}

std::string describe(const VehicleLimits& v) {
  return "speed " + std::to_string(v.speed_mps) + " m/s, l_min " + std::to_string(v.min_leg_length_m) +
         " m, max turn " + std::to_string(v.max_turn_rad / deg) + " deg, turn radius " +
         std::to_string(v.turn_radii().horizontal_m) + " m";
}

TEST(PlannerCompleteness, EveryPlannerFindsAPathWhereTheTestCertifiedOne) {
  std::mt19937_64 rng(20261225);
  int built = 0, tries = 0;
  std::map<std::string, int> found_by;
  while (built < worlds && tries < 20 * worlds) {
    ++tries;
    WitnessWorld w = tries % 2 ? zone_world(rng) : ridge_world(rng);
    // The witness is sure to be well inside the range: l_max is fixed from it.
    double witness_length = 0.0;
    for (std::size_t i = 1; i < w.witness.size(); ++i) witness_length += (w.witness[i] - w.witness[i - 1]).norm();
    const test::World world(w.spec, w.vehicle);
    const Vec3 start = w.witness.front(), goal = w.witness.back();
    const double range = std::max(1.2 * witness_length, w.vehicle.resolved_max_range_m(start, goal));
    if (!world.validator->validate(w.witness, range).feasible()) continue;  // not a witness: draw again
    // The straight line must not be certified, or the world asks nothing of the lattice.
    if (world.validator->validate(std::vector<Vec3>{start, goal}, range).feasible()) continue;
    ++built;
    for (const char* name : planners) {
      const auto planner = make_global_planner(name);
      const PlanResult r = planner->plan(world.problem(start, goal, range), {});
      EXPECT_TRUE(r.feasible()) << name << " in world " << built << " (" << w.what << "; " << describe(w.vehicle)
                                << "): " << to_string(r.status) << ": " << r.reason;
      // How each was found, for the record (docs/planners.md).
      const std::string how = r.reason.empty() ? "the first lattice" : r.reason.substr(0, r.reason.find(" ("));
      ++found_by[how];
      if (r.found()) {
        EXPECT_EQ(r.trajectory.points.front(), start);
        EXPECT_EQ(r.trajectory.points.back(), goal);
      }
    }
  }
  for (const auto& [how, n] : found_by) std::printf("[ found by ] %3d x %s\n", n, how.c_str());
  ASSERT_EQ(built, worlds) << "only " << built << " witnesses in " << tries << " draws";
}

class SafetyFindingPlan : public testing::TestWithParam<const char*> {};

TEST_P(SafetyFindingPlan, EverySparsePlannerFindsTheCertifiedPath) {
  const std::filesystem::path file = std::filesystem::path(UAVPLAN_SHARED_DATA_DIR) / "safety-findings" / GetParam();
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const Scenario scenario = load_scenario_file(file);
  const auto map = shared_planning_map(scenario);
  const TrajectoryValidator validator(*map, scenario.vehicle);
  const CostModel cost(*map, scenario.cost);
  const PlanningProblem problem{*map,
                                scenario.vehicle,
                                validator,
                                cost,
                                scenario.start,
                                scenario.goal,
                                scenario.vehicle.resolved_max_range_m(scenario.start, scenario.goal)};
  for (const char* name : planners) {
    const PlanResult r = make_global_planner(name)->plan(problem, {});
    EXPECT_TRUE(r.feasible()) << name << ": " << to_string(r.status) << ": " << r.reason;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, SafetyFindingPlan,
                         testing::Values("P1-flat-short-legs-no-path.yaml", "P1-mountain-lmin50-no-path.yaml",
                                         "P2-diagonal-gap-no-path.yaml"),
                         [](const testing::TestParamInfo<const char*>& param_info) {
                           std::string name =
                               std::string(param_info.param).substr(0, 2) + "_" + std::to_string(param_info.index);
                           return name;
                         });

}  // namespace
}  // namespace uavplan
