// The peers under Google Benchmark (built only with UAVPLAN_WITH_PEERS): OMPL's planners on
// the paper scenes for a fixed wall-clock budget each (counters: J of the final path by
// our cost model and our validator's verdict on it), and pagmo2's algorithms against our
// DE on the mountain pop-up of bench/de_bench.cpp at DE's evaluation count. Meant to run
// briefly (--benchmark_min_time small); `uavplan bench peers` is the full comparison.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/peers/ompl_global_planner.hpp"
#include "uavplan/peers/pagmo_local_peers.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

using namespace uavplan;

const Mission& scene(const std::string& which) {
  static const Mission mountain =
      Mission::from_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-mountain.yaml");
  static const Mission urban = Mission::from_file(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/paper-urban.yaml");
  return which == "mountain" ? mountain : urban;
}

void ompl_plan(benchmark::State& state, OmplPlannerKind kind, const std::string& which) {
  const PlanningProblem pb = scene(which).problem();
  const double budget_s = double(state.range(0)) / 1000.0;
  OmplGlobalPlanner planner({.kind = kind});
  PlanResult r;
  for (auto _ : state) {
    r = planner.plan(pb, {.time_budget_s = budget_s});
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
  state.counters["found"] = r.found() ? 1.0 : 0.0;
  state.counters["J"] = r.found() ? r.cost.total : 0.0;
  state.counters["feasible"] = r.feasible() ? 1.0 : 0.0;
  state.counters["violations"] = double(r.verdict.violations.size());
  state.counters["first_s"] = planner.history().empty() ? -1.0 : planner.history().front().time_s;
}

/// The mountain pop-up of bench/de_bench.cpp.
struct PopUp {
  Scenario scenario = builtin_paper_mountain();
  EquivalentDigitalMap map{scenario.map, scenario.vehicle.certified_lateral_margin_m()};
  TrajectoryValidator validator{map, scenario.vehicle};
  CostModel cost{map, scenario.cost};
  Vec3 approach_from{32000, 8000, 800};
  Vec3 local_start{32000, 9500, 800};
  Vec3 local_goal{32000, 20500, 800};
  Vec3 depart_to{32000, 22000, 800};

  PopUp() {
    for (const PopUpEvent& e : scenario.events) {
      if (e.threat) map.add_threat(*e.threat);
    }
    if (validator.segment_ok(local_start, local_goal)) {
      throw std::logic_error("bench scene: the pop-up threat must cut the reference leg");
    }
  }
  LocalProblem problem(std::uint64_t seed) const {
    return LocalProblem{map,
                        scenario.vehicle,
                        validator,
                        cost,
                        approach_from,
                        local_start,
                        local_goal,
                        depart_to,
                        1.5 * (local_goal - local_start).norm(),
                        0.05,
                        seed};
  }
};

const PopUp& pop_up() {
  static const PopUp p;
  return p;
}

void counters(benchmark::State& state, const LocalResult& r) {
  state.counters["J"] = r.cost.total;
  state.counters["feasible"] = r.status == LocalStatus::Success ? 1.0 : 0.0;
  state.counters["evaluations"] = double(r.evaluations);
}

void BM_OursDe(benchmark::State& state) {
  DeLocalReplanner de;
  LocalResult r;
  for (auto _ : state) r = de.replan(pop_up().problem(1));
  counters(state, r);
}

void pagmo_replan(benchmark::State& state, PagmoAlgorithm algorithm) {
  // DE's own count on this problem and seed sets the budget.
  static const std::size_t budget = DeLocalReplanner().replan(pop_up().problem(1)).evaluations;
  PagmoLocalOptions o;
  o.algorithm = algorithm;
  o.evaluations = budget;
  LocalResult r;
  for (auto _ : state) r = run_pagmo_local(pop_up().problem(1), o);
  counters(state, r);
}

void BM_Ompl_RrtStar_Mountain(benchmark::State& s) { ompl_plan(s, OmplPlannerKind::RrtStar, "mountain"); }
void BM_Ompl_InformedRrtStar_Mountain(benchmark::State& s) {
  ompl_plan(s, OmplPlannerKind::InformedRrtStar, "mountain");
}
void BM_Ompl_BitStar_Mountain(benchmark::State& s) { ompl_plan(s, OmplPlannerKind::BitStar, "mountain"); }
void BM_Ompl_RrtConnect_Mountain(benchmark::State& s) { ompl_plan(s, OmplPlannerKind::RrtConnect, "mountain"); }
void BM_Ompl_RrtStar_Urban(benchmark::State& s) { ompl_plan(s, OmplPlannerKind::RrtStar, "urban"); }
void BM_Ompl_BitStar_Urban(benchmark::State& s) { ompl_plan(s, OmplPlannerKind::BitStar, "urban"); }
void BM_Pagmo_De(benchmark::State& s) { pagmo_replan(s, PagmoAlgorithm::De); }
void BM_Pagmo_Sade(benchmark::State& s) { pagmo_replan(s, PagmoAlgorithm::Sade); }
void BM_Pagmo_De1220(benchmark::State& s) { pagmo_replan(s, PagmoAlgorithm::De1220); }
void BM_Pagmo_Cmaes(benchmark::State& s) { pagmo_replan(s, PagmoAlgorithm::Cmaes); }
void BM_Pagmo_Pso(benchmark::State& s) { pagmo_replan(s, PagmoAlgorithm::Pso); }

// Argument: the OMPL wall-clock budget in milliseconds.
void budgets(benchmark::internal::Benchmark* b) {
  b->Arg(50)->Arg(500)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_Ompl_RrtStar_Mountain)->Apply(budgets);
BENCHMARK(BM_Ompl_InformedRrtStar_Mountain)->Apply(budgets);
BENCHMARK(BM_Ompl_BitStar_Mountain)->Apply(budgets);
BENCHMARK(BM_Ompl_RrtConnect_Mountain)->Apply(budgets);
BENCHMARK(BM_Ompl_RrtStar_Urban)->Apply(budgets);
BENCHMARK(BM_Ompl_BitStar_Urban)->Apply(budgets);
BENCHMARK(BM_OursDe)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pagmo_De)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pagmo_Sade)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pagmo_De1220)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pagmo_Cmaes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pagmo_Pso)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  set_ompl_seed(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
