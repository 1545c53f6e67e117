// Global planning time on the paper scenes (SPEC §9): sparse A* and improved sparse A*,
// one full plan() per iteration on a warm planner (the workspace is reused, as when a
// mission planner re-plans). Counters: expansions, path length and J of the last plan.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <type_traits>

#include "uavplan/facade/mission.hpp"
#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"
#include "uavplan/planners/sparse_astar.hpp"

namespace {

using namespace uavplan;

const Mission& scene(const std::string& which) {
  // One map per scene for the whole run: building it is not what is measured.
  static const Mission mountain =
      Mission::from_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-mountain.yaml");
  static const Mission urban = Mission::from_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-urban.yaml");
  return which == "mountain" ? mountain : urban;
}

template <class Planner, class Options = void>
void plan_scene(benchmark::State& state, const std::string& which, const Options* options = nullptr) {
  const PlanningProblem pb = scene(which).problem();
  Planner planner = [&] {
    if constexpr (std::is_void_v<Options>)
      return Planner();
    else
      return options ? Planner(*options) : Planner();
  }();
  PlanResult r;
  for (auto _ : state) {
    r = planner.plan(pb, {});
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
  if (!r.found()) {
    state.SkipWithError(r.reason.c_str());
    return;
  }
  state.counters["expanded"] = double(r.stats.nodes_expanded);
  state.counters["length_km"] = r.cost.length_m / 1000.0;
  state.counters["J"] = r.cost.total;
  state.counters["feasible"] = r.verdict.feasible() ? 1.0 : 0.0;
}

void BM_SparseAStar_Mountain(benchmark::State& st) { plan_scene<SparseAStar>(st, "mountain"); }
void BM_ImprovedSparseAStar_Mountain(benchmark::State& st) { plan_scene<ImprovedSparseAStar>(st, "mountain"); }
void BM_SparseAStar_Urban(benchmark::State& st) { plan_scene<SparseAStar>(st, "urban"); }
void BM_ImprovedSparseAStar_Urban(benchmark::State& st) { plan_scene<ImprovedSparseAStar>(st, "urban"); }

// The faster, stronger search (docs/performance.md): the obstacle-aware cost-to-go
// heuristic, and for the improved planner the shortcut and waypoint-relaxation stage too.
SparseAStarOptions fast_search() {
  SparseAStarOptions o;
  o.obstacle_aware_heuristic = true;
  return o;
}
ImprovedSparseAStarOptions fast_improved() {
  ImprovedSparseAStarOptions o;
  o.search = fast_search();
  o.shortcut = o.relax_waypoints = true;
  return o;
}
// Only the heuristic: the same stages as the default improved planner.
ImprovedSparseAStarOptions heuristic_only_improved() {
  ImprovedSparseAStarOptions o;
  o.search = fast_search();
  return o;
}
const SparseAStarOptions fast_sparse_options = fast_search();
const ImprovedSparseAStarOptions fast_improved_options = fast_improved();
const ImprovedSparseAStarOptions heuristic_improved_options = heuristic_only_improved();
void BM_SparseAStarCostToGo_Mountain(benchmark::State& st) {
  plan_scene<SparseAStar>(st, "mountain", &fast_sparse_options);
}
void BM_SparseAStarCostToGo_Urban(benchmark::State& st) { plan_scene<SparseAStar>(st, "urban", &fast_sparse_options); }
void BM_ImprovedCostToGo_Mountain(benchmark::State& st) {
  plan_scene<ImprovedSparseAStar>(st, "mountain", &heuristic_improved_options);
}
void BM_ImprovedCostToGo_Urban(benchmark::State& st) {
  plan_scene<ImprovedSparseAStar>(st, "urban", &heuristic_improved_options);
}
void BM_ImprovedCostToGoRelaxed_Mountain(benchmark::State& st) {
  plan_scene<ImprovedSparseAStar>(st, "mountain", &fast_improved_options);
}
void BM_ImprovedCostToGoRelaxed_Urban(benchmark::State& st) {
  plan_scene<ImprovedSparseAStar>(st, "urban", &fast_improved_options);
}
BENCHMARK(BM_SparseAStarCostToGo_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedCostToGo_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedCostToGoRelaxed_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SparseAStarCostToGo_Urban)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedCostToGo_Urban)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedCostToGoRelaxed_Urban)->Unit(benchmark::kMillisecond);

// The refined planner (refined_sparse_astar_options), and the same sweep of its weighted
// A* factor (arg 0 / 10) and climb branches (arg 1) on the paper scenes that
// uavplan_pairs_sweep made over the random pairs, which chose them.
void BM_Refined_Mountain(benchmark::State& st) { plan_scene<RefinedSparseAStar>(st, "mountain"); }
void BM_Refined_Urban(benchmark::State& st) { plan_scene<RefinedSparseAStar>(st, "urban"); }
BENCHMARK(BM_Refined_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Refined_Urban)->Unit(benchmark::kMillisecond);
void weighted(benchmark::State& state, const std::string& which) {
  ImprovedSparseAStarOptions o = fast_improved();
  o.search.heuristic_weight = double(state.range(0)) / 10.0;
  o.search.climb_branches = int(state.range(1));
  plan_scene<ImprovedSparseAStar>(state, which, &o);
}
void BM_RefinedSweep_Mountain(benchmark::State& st) { weighted(st, "mountain"); }
void BM_RefinedSweep_Urban(benchmark::State& st) { weighted(st, "urban"); }
// And the weights an approximate first answer would take (issue 10's 10 ms mountain plan).
BENCHMARK(BM_RefinedSweep_Mountain)
    ->ArgsProduct({{10, 11, 12}, {5, 9, 13}})
    ->ArgsProduct({{15, 20, 30}, {9}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefinedSweep_Urban)
    ->ArgsProduct({{10, 11, 12}, {5, 9, 13}})
    ->ArgsProduct({{15, 20, 30}, {9}})
    ->Unit(benchmark::kMillisecond);

// Ablation of the improvement stages: arg 0 = none (sparse A*), 1 = (a) feature points,
// 2 = (a)+(b) redundant-point rejection, 3 = (a)+(b)+(c) without terrain following,
// 4 = all (the default). The counters give length and J per configuration.
void ablation(benchmark::State& state, const std::string& which) {
  const PlanningProblem pb = scene(which).problem();
  const auto stages = state.range(0);
  ImprovedSparseAStarOptions o;
  o.extract_feature_points = stages >= 1;
  o.reject_redundant_points = stages >= 2;
  o.secondary_optimisation = stages >= 3;
  o.follow_terrain = stages >= 4;
  ImprovedSparseAStar planner(o);
  PlanResult r;
  for (auto _ : state) {
    r = planner.plan(pb, {});
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
  state.counters["waypoints"] = double(r.trajectory.size());
  state.counters["length_km"] = r.cost.length_m / 1000.0;
  state.counters["J"] = r.cost.total;
  state.counters["feasible"] = r.verdict.feasible() ? 1.0 : 0.0;
}
void BM_Ablation_Mountain(benchmark::State& st) { ablation(st, "mountain"); }
void BM_Ablation_Urban(benchmark::State& st) { ablation(st, "urban"); }
BENCHMARK(BM_Ablation_Mountain)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ablation_Urban)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// The facade's call, a new planner each time: what `uavplan.Mission.plan()` runs, so that
// bench/python/plan_overhead.py measures Python's own cost against it in the same run.
void facade_plan(benchmark::State& state, const std::string& which) {
  const Mission& mission = scene(which);
  PlanResult r;
  for (auto _ : state) {
    r = mission.plan();
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
  if (!r.found()) state.SkipWithError(r.reason.c_str());
  state.counters["J"] = r.cost.total;
}
void BM_MissionPlan_Mountain(benchmark::State& st) { facade_plan(st, "mountain"); }
void BM_MissionPlan_Urban(benchmark::State& st) { facade_plan(st, "urban"); }
BENCHMARK(BM_MissionPlan_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MissionPlan_Urban)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_SparseAStar_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedSparseAStar_Mountain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SparseAStar_Urban)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImprovedSparseAStar_Urban)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
