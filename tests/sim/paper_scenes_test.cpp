// End to end on the paper's scenes: the reference (planned once by improved sparse A* and
// stored in tests/sim/data, so the test does not pay for global planning in Debug) is
// flown with the real DE and sparse-A* local replanners; the pop-up threat (mountain) and
// the new no-fly zone (urban) must cut it, be detected in flight and be avoided.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <thread>
#include <vector>

#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan {
namespace {

namespace fs = std::filesystem;

struct PaperCase {
  const char* scenario;
  const char* reference;
  const char* local;
  /// The replanner needs more work than an unoptimised build does in a test-sized budget
  /// (DE on the urban scene: ~25 generations; sparse A* on the mountain: thousands of
  /// expansions): there only the cut, the detection and the attempt are checked.
  bool needs_optimised_build = false;
};

class PaperScene : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperScene, PopUpCutsTheReferenceAndIsAvoidedInFlight) {
  const PaperCase c = GetParam();
  const Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / c.scenario);
  const Trajectory reference = read_trajectory_csv(fs::path(UAVPLAN_TEST_DATA_DIR) / c.reference);
  const EquivalentDigitalMap map = planning_map(scenario);
  const double l_max = scenario.vehicle.resolved_max_range_m(scenario.start, scenario.goal);
  {
    const TrajectoryValidator before(map, scenario.vehicle);
    ASSERT_TRUE(before.validate(reference.points, l_max).feasible())
        << "stored reference is stale for " << c.scenario << ": re-plan it with `uavplan run`";
  }
  ASSERT_FALSE(scenario.events.empty());

  SimulationOptions options;
  // No wall-clock budget decides the outcome: the replanners stop on their own rules (DE on
  // stall or convergence, sparse A* when it finds the goal), so the test passes or fails
  // the same in an optimised, a Debug or a sanitizer build, on a busy machine or not. The
  // cap only bounds a runaway.
  options.local_time_budget_s = 120.0;
  options.max_local_goal_tries = 2;
  const FlightSimulator sim(map, scenario.vehicle, scenario.cost, options);
  auto local = make_local_replanner(c.local);
  const SimulationResult r = sim.run(reference.points, scenario.events, local.get(), nullptr, scenario.seed);

  // The event cuts the reference: on the final map the reference is no longer feasible.
  const TrajectoryValidator after(*r.final_map, scenario.vehicle);
  EXPECT_FALSE(after.validate(reference.points, l_max).feasible());
  ASSERT_FALSE(r.detections.empty());
  EXPECT_GT(r.detections[0].time_s, 0.0);
  // Seen kilometres ahead and repaired: it left reaction distance, whatever the streets.
  EXPECT_FALSE(r.detections[0].no_reaction_distance);
  ASSERT_FALSE(r.replans.empty());
  std::string attempts;
  for (const auto& a : r.replans[0].attempts) {
    attempts += "\n  " + a.planner + " -> goal " + std::to_string(a.goal_index) + ": " + a.status + ", " +
                std::to_string(a.latency_s) + " s, " + std::to_string(a.iterations) + " it, " + a.reason;
  }
  EXPECT_FALSE(r.replans[0].attempts.empty());
#ifndef NDEBUG
  if (c.needs_optimised_build) return;
#endif
  EXPECT_TRUE(r.replans[0].accepted) << r.replans[0].reason << attempts;
  EXPECT_EQ(r.status, MissionStatus::GoalReached) << r.reason;
  EXPECT_TRUE(r.flown_verdict.feasible());
  EXPECT_TRUE(r.final_waypoints_verdict.feasible());
  EXPECT_TRUE(r.success());
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, PaperScene,
    ::testing::Values(PaperCase{"scenarios/paper-mountain.yaml", "paper-mountain-reference.csv", "de"},
                      PaperCase{"scenarios/paper-urban.yaml", "paper-urban-reference.csv", "de", true},
                      PaperCase{"scenarios/paper-mountain.yaml", "paper-mountain-reference.csv", "sparse-astar", true}),
    [](const ::testing::TestParamInfo<PaperCase>& param_info) {
      std::string name = fs::path(param_info.param.scenario).stem().string() + "_" + param_info.param.local;
      for (char& ch : name) {
        if (ch == '-') ch = '_';
      }
      return name;
    });

// Issue 34: with the clock cutting the DE replanner's lattice search at 0.3 s, the
// demo's detour (`uavplan run -`, seeds 2-4) came out 29,251-30,116 instead of 31,006.5
// under eight busy loops. Every stage of a decision is now bounded by a count, the clock
// only a cap far above: the flight with the default budgets on a machine made busy is the
// flight with budgets a thousand times larger. (An unoptimised build is 10-30 times
// slower, so there the default caps could cut a stage: there the test is not run.)
void expect_the_same_flight_busy_and_without_a_clock(const char* scene, const char* reference_csv,
                                                     std::initializer_list<std::uint64_t> seeds) {
  const Scenario scenario = load_scenario_file(fs::path(UAVPLAN_SOURCE_DIR) / scene);
  const Trajectory reference = read_trajectory_csv(fs::path(UAVPLAN_TEST_DATA_DIR) / reference_csv);
  const EquivalentDigitalMap map = planning_map(scenario);
  auto fly = [&](const SimulationOptions& options, std::uint64_t seed) {
    const FlightSimulator sim(map, scenario.vehicle, scenario.cost, options);
    auto local = make_local_replanner("de");
    auto fallback = make_global_planner("improved-sparse-astar");
    return sim.run(reference.points, scenario.events, local.get(), fallback.get(), seed);
  };
  SimulationOptions unhurried;
  unhurried.local_time_budget_s *= 1000.0;
  unhurried.global_fallback_options.time_budget_s *= 1000.0;
  for (std::uint64_t seed : seeds) {
    SCOPED_TRACE(seed);
    std::atomic<bool> busy{true};
    std::vector<std::thread> loads;
    for (int k = 0; k < 4; ++k) {
      loads.emplace_back([&busy] {
        volatile double x = 1.0;
        while (busy.load(std::memory_order_relaxed)) x = x * 1.0000001;
      });
    }
    const SimulationResult loaded = fly(SimulationOptions{}, seed);
    busy = false;
    for (std::thread& t : loads) t.join();
    const SimulationResult alone = fly(unhurried, seed);
    ASSERT_FALSE(loaded.replans.empty());
    EXPECT_TRUE(loaded.success()) << loaded.reason;
    ASSERT_EQ(loaded.replans.size(), alone.replans.size());
    for (std::size_t i = 0; i < loaded.replans.size(); ++i) {
      ASSERT_EQ(loaded.replans[i].attempts.size(), alone.replans[i].attempts.size());
      for (std::size_t k = 0; k < loaded.replans[i].attempts.size(); ++k) {
        const ReplanAttempt &a = loaded.replans[i].attempts[k], &b = alone.replans[i].attempts[k];
        EXPECT_NE(a.stop_reason, "time budget");
        EXPECT_EQ(a.evaluations, b.evaluations);
        EXPECT_EQ(a.iterations, b.iterations);
        EXPECT_EQ(a.detour_cost.total, b.detour_cost.total);
      }
    }
    EXPECT_EQ(loaded.final_waypoints, alone.final_waypoints);
    EXPECT_EQ(loaded.flown.points, alone.flown.points);
  }
}

TEST(PaperScene, TheMountainsDecisionIsTheSameOnABusyMachineAsWithoutAClock) {
#ifndef NDEBUG
  GTEST_SKIP() << "the default clock caps are set for an optimised build";
#endif
  expect_the_same_flight_busy_and_without_a_clock("scenarios/paper-mountain.yaml", "paper-mountain-reference.csv",
                                                  {2u, 4u});
}

// The city's pop-up: DE's calls there evolved the longest (tens of thousands of
// evaluations before the counts), so the clock met them first.
TEST(PaperScene, TheCitysDecisionIsTheSameOnABusyMachineAsWithoutAClock) {
#ifndef NDEBUG
  GTEST_SKIP() << "the default clock caps are set for an optimised build";
#endif
  expect_the_same_flight_busy_and_without_a_clock("scenarios/paper-urban.yaml", "paper-urban-reference.csv", {1u, 2u});
}

TEST(PaperScene, BuiltInMountainIsTheFileAndItsPopUpIsDetectedBySensor) {
  const Scenario builtin = builtin_paper_mountain();
  ASSERT_EQ(builtin.events.size(), 1u);
  EXPECT_EQ(builtin.events[0].detection, PopUpEvent::Detection::Sensor);
  // Detected in flight: the sensor range is shorter than the threat's distance from the start.
  EXPECT_LT(builtin.vehicle.sensor_range_m, (builtin.events[0].anchor() - horizontal(builtin.start)).norm());
}

}  // namespace
}  // namespace uavplan

namespace uavplan {
namespace {

TEST(MissionRunner, SmallSceneEndToEndWithRealPlanners) {
  const Scenario scenario = load_scenario_file(std::filesystem::path(UAVPLAN_TEST_DATA_DIR) / "small-pop-up.yaml");
  MissionConfig config;  // improved sparse A* + DE; DE stops on stall, not on a budget
  config.simulation.local_time_budget_s = 120.0;
  const MissionRun run = run_mission(scenario, config);
  ASSERT_TRUE(run.global.feasible()) << run.global.reason;
  ASSERT_TRUE(run.flight);
  EXPECT_EQ(run.seed, scenario.seed);
  ASSERT_EQ(run.flight->replans.size(), 1u);
  EXPECT_TRUE(run.flight->replans[0].accepted) << run.flight->replans[0].reason;
  EXPECT_GT(run.flight->replans[0].iterations, 0u);
  EXPECT_TRUE(run.success());
}

TEST(MissionRunner, UnknownReplannerNameIsAnInputError) {
  EXPECT_THROW((void)make_local_replanner("genetic"), InputError);
  EXPECT_EQ(make_local_replanner("none"), nullptr);
}

// Reports name the local replanner by name(): each name the CLI takes must come back as
// itself, so that a run with the chord frame alone is never reported as the default.
TEST(MissionRunner, EveryLocalReplannerReportsTheNameItWasMadeBy) {
  int made = 0;
  for (const std::string& name : local_replanner_names()) {
    const auto local = make_local_replanner(name);
    if (name == "none") continue;
    ASSERT_NE(local, nullptr) << name;
    EXPECT_EQ(local->name(), name);
    ++made;
  }
  EXPECT_EQ(made, 12);  // de, de-chord, de-lattice, de-paper and its seven one-addition rows, sparse-astar
  // A de-paper name not listed (two additions, any order) is taken, and reports its
  // additions in their canonical order; a misspelt one is refused.
  EXPECT_EQ(make_local_replanner("de-paper+polish+seed")->name(), "de-paper+seed+polish");
  EXPECT_THROW((void)make_local_replanner("de-paper+polsih"), InputError);
  const auto chord = make_local_replanner("de-chord");
  const auto* de = dynamic_cast<const DeLocalReplanner*>(chord.get());
  ASSERT_NE(de, nullptr);
  EXPECT_EQ(de->options().lattice_frame_budget_fraction, 0.0);  // no rescue
  const auto default_de = make_local_replanner("de");
  const auto* rescued = dynamic_cast<const DeLocalReplanner*>(default_de.get());
  ASSERT_NE(rescued, nullptr);
  EXPECT_GT(rescued->options().lattice_frame_budget_fraction, 0.0);
  // A configuration the CLI does not offer reports no name it does.
  DeLocalReplannerOptions lattice_only;
  lattice_only.lattice_use = DeLatticeUse::Instead;
  const std::string only(DeLocalReplanner(lattice_only).name());
  const std::vector<std::string> offered = local_replanner_names();
  EXPECT_EQ(std::count(offered.begin(), offered.end(), only), 0) << only;
}

}  // namespace
}  // namespace uavplan

namespace uavplan {
namespace {

/// With a generation limit instead of a wall-clock stop, a flight with DE replanning is
/// reproducible under its seed.
TEST(MissionRunner, DeFlightIsReproducibleUnderItsSeed) {
  const Scenario scenario = load_scenario_file(std::filesystem::path(UAVPLAN_TEST_DATA_DIR) / "small-pop-up.yaml");
  const EquivalentDigitalMap map = planning_map(scenario);
  const Trajectory reference{{{1000, 0, 300},
                              {3000, 0, 300},
                              {5000, 0, 300},
                              {7000, 0, 300},
                              {9000, 0, 300},
                              {11000, 0, 300},
                              {13000, 0, 300}},
                             {},
                             {}};
  SimulationOptions options;
  options.local_time_budget_s = 60.0;  // never reached: the generation limit stops DE
  const FlightSimulator sim(map, scenario.vehicle, scenario.cost, options);
  auto fly = [&](std::uint64_t seed) {
    DeLocalReplannerOptions de;
    de.de.max_generations = 25;
    DeLocalReplanner local(de);
    return sim.run(reference.points, scenario.events, &local, nullptr, seed);
  };
  const SimulationResult a = fly(5);
  const SimulationResult b = fly(5);
  ASSERT_EQ(a.replans.size(), 1u);
  EXPECT_TRUE(a.replans[0].accepted) << a.replans[0].reason;
  EXPECT_EQ(a.final_waypoints, b.final_waypoints);
  EXPECT_EQ(a.flown.points, b.flown.points);
  EXPECT_TRUE(a.success());
}

}  // namespace
}  // namespace uavplan
