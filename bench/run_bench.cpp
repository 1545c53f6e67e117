// The stages of `uavplan run` on the paper scenes (issue: the whole run), each timed on
// its own so that a profile of the whole process can be read against them: loading a
// scenario (which builds the planning map once to check the start and goal), building
// the planning map, the global plan and the flight with DE replanning. Writing the run
// directory is left to the CLI's own timing (docs/performance.md, "The whole run").
#include <benchmark/benchmark.h>

#include <string>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace {

using namespace uavplan;

std::string scene_file(const std::string& which) {
  return std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-" + which + ".yaml";
}

void load(benchmark::State& state, const std::string& which) {
  const std::string file = scene_file(which);
  for (auto _ : state) {
    Scenario s = load_scenario_file(file);
    benchmark::DoNotOptimize(s.checked_map.get());
  }
}

void build_map(benchmark::State& state, const std::string& which) {
  const Scenario s = load_scenario_file(scene_file(which));
  for (auto _ : state) {
    const EquivalentDigitalMap map(s.map, s.vehicle.certified_lateral_margin_m());
    benchmark::DoNotOptimize(map.fused_grid_everywhere().spacing_m());
  }
}

void fly(benchmark::State& state, const std::string& which) {
  const Scenario s = load_scenario_file(scene_file(which));
  MissionRun run;
  for (auto _ : state) {
    run = run_mission(s, MissionConfig{});
    benchmark::DoNotOptimize(run.flight);
  }
  if (!run.success()) state.SkipWithError("the mission did not succeed");
}

void BM_LoadScenario_Mountain(benchmark::State& s) { load(s, "mountain"); }
void BM_LoadScenario_Urban(benchmark::State& s) { load(s, "urban"); }
void BM_PlanningMap_Mountain(benchmark::State& s) { build_map(s, "mountain"); }
void BM_PlanningMap_Urban(benchmark::State& s) { build_map(s, "urban"); }
void BM_Mission_Mountain(benchmark::State& s) { fly(s, "mountain"); }
void BM_Mission_Urban(benchmark::State& s) { fly(s, "urban"); }

}  // namespace

BENCHMARK(BM_LoadScenario_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadScenario_Urban)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanningMap_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanningMap_Urban)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mission_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mission_Urban)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
