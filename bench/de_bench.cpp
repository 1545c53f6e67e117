// Latency of one local replan on the paper's mountain scene (SPEC §9) with its pop-up
// threat at (32, 15) km cutting a straight reference leg flown north along x = 32 km at
// 800 m: DE (with and without the final polish, the ablation rows, the adaptive variants)
// against the sparse-A* local replanner.
// Each repetition is one replan with its own seed, so the repetition statistics (mean,
// median, p90, p99) are the latency distribution of a single replan. Every benchmark flies
// seeds 1, 2, ... of its own, so what it measures does not depend on which others
// --benchmark_filter runs before it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/local/de_local_replanner.hpp"
#include "uavplan/local/sparse_astar_local_replanner.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

using namespace uavplan;

/// The pop-up situation, built once per benchmark.
struct PopUpScene {
  Scenario scenario = builtin_paper_mountain();
  EquivalentDigitalMap map{scenario.map, scenario.vehicle.certified_lateral_margin_m()};
  TrajectoryValidator validator{map, scenario.vehicle};
  CostModel cost{map, scenario.cost};
  // The reference leg: clear of the static terrain and threats, cut by the pop-up.
  Vec3 approach_from{32000, 8000, 800};
  Vec3 local_start{32000, 9500, 800};  // detection at 6 km sensor range, plus lead
  Vec3 local_goal{32000, 20500, 800};
  Vec3 depart_to{32000, 22000, 800};

  PopUpScene() {
    if (!validator.segment_ok(local_start, local_goal)) {
      throw std::logic_error("bench scene: the reference leg must be clear before the pop-up");
    }
    for (const PopUpEvent& e : scenario.events) {
      if (e.threat) map.add_threat(*e.threat);
    }
    if (validator.segment_ok(local_start, local_goal)) {
      throw std::logic_error("bench scene: the pop-up threat must cut the reference leg");
    }
  }

  LocalProblem problem(std::uint64_t seed, double budget_s) const {
    return LocalProblem{map,
                        scenario.vehicle,
                        validator,
                        cost,
                        approach_from,
                        local_start,
                        local_goal,
                        depart_to,
                        1.5 * (local_goal - local_start).norm(),
                        budget_s,
                        seed};
  }
};

const PopUpScene& scene() {
  static const PopUpScene s;  // built on first use, read-only afterwards
  return s;
}

/// One benchmark's repetitions, counted: repetition k replans with seed k.
struct RepetitionSeeds {
  std::uint64_t last = 0;
  std::uint64_t next() { return ++last; }
};

// The mission's cap (SimulationOptions::local_time_budget_s): every replanner stops on its
// own rule long before it, so the result does not depend on the machine's load.
void run_replans(benchmark::State& state, LocalReplanner& replanner, RepetitionSeeds& seeds, double budget_s = 1.0) {
  const PopUpScene& s = scene();
  const std::uint64_t seed = seeds.next();
  LocalResult r;
  for (auto _ : state) {
    r = replanner.replan(s.problem(seed, budget_s));
    benchmark::DoNotOptimize(r.detour.data());
  }
  state.counters["cost"] = r.cost.total;
  state.counters["length_m"] = r.cost.length_m;
  state.counters["feasible"] = r.status == LocalStatus::Success ? 1.0 : 0.0;
  state.counters["generations"] = double(r.iterations);
  state.counters["evaluations"] = double(r.evaluations);
}

void BM_DeReplan(benchmark::State& state) {
  DeLocalReplanner de;
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

void BM_DeReplanNoPolish(benchmark::State& state) {
  DeLocalReplannerOptions o;
  o.polish_evaluations = 0;
  DeLocalReplanner de(o);
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

// What the generations add: the seeded shapes and the polish alone, and DE run for 1000
// generations with no stall stop and a budget that never binds.
void BM_SeedsAndPolishOnly(benchmark::State& state) {
  DeLocalReplannerOptions o;
  o.de.max_generations = 0;
  DeLocalReplanner de(o);
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

// Against the 3 ms bar (about 600 evaluations of the pop-up's fitness): a short
// evolution, and as its control the seeds with a polish of as many evaluations. Args:
// population, generations, polish evaluations. Each row flies seeds 1..N of its own.
void BM_ShortEvolution(benchmark::State& state) {
  DeLocalReplannerOptions o;
  o.de.population = std::size_t(state.range(0));
  o.de.max_generations = std::size_t(state.range(1));
  o.polish_evaluations = std::size_t(state.range(2));
  DeLocalReplanner de(o);
  static std::map<std::array<std::int64_t, 3>, RepetitionSeeds> seeds;
  run_replans(state, de, seeds[{state.range(0), state.range(1), state.range(2)}]);
}

void BM_DeReplan1000Generations(benchmark::State& state) {
  DeLocalReplannerOptions o;
  o.de.max_generations = 1000;
  o.de.stall_generations = 0;
  DeLocalReplanner de(o);
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds, 10.0);
}

// The ablation of docs/local-replanning.md: the paper's Algorithm 1 (uniform start, no
// polish), DE alone from a uniform start (with the polish), and the other strategies.
// de: the engine's settings for the row.
DeLocalReplannerOptions ablation(DeInitialPopulation start, DeOptions de, bool polish) {
  DeLocalReplannerOptions o;
  o.initial_population = start;
  o.de = de;
  if (!polish) o.polish_evaluations = 0;
  return o;
}

/// Table 1's settings with this strategy and the replanner's stall stop: the rows as the
/// ablation measured them, whatever the replanner's default becomes.
DeOptions table1(DeStrategy strategy) { return DeOptions{.strategy = strategy, .stall_generations = 40}; }

void BM_PaperAlgorithm1(benchmark::State& state) {
  DeLocalReplanner de(ablation(DeInitialPopulation::Uniform, table1(DeStrategy::RandOneBin), false));
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

void BM_DeOnlyUniformStart(benchmark::State& state) {
  DeLocalReplanner de(ablation(DeInitialPopulation::Uniform, DeLocalReplannerOptions{}.de, true));
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

void BM_JdeReplan(benchmark::State& state) {
  DeLocalReplanner de(ablation(DeInitialPopulation::Seeded, table1(DeStrategy::JDE), true));
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

// The default before SHADE: the paper's fixed F and CR from the seeded start.
void BM_RandOneBinReplan(benchmark::State& state) {
  DeLocalReplanner de(ablation(DeInitialPopulation::Seeded, table1(DeStrategy::RandOneBin), true));
  static RepetitionSeeds seeds;
  run_replans(state, de, seeds);
}

// The candidate that won the pop-up against pagmo2 and was not made the default
// (docs/local-replanning.md, "SHADE's archive and a high starting CR"): SHADE with its
// archive, CR history from 0.9, spread stop 1e-4.
void BM_ShadeArchiveReplan(benchmark::State& state) {
  DeOptions de = table1(DeStrategy::Shade);
  de.archive = true;
  de.shade_memory_cr = 0.9;
  de.tolerance = 1e-4;
  DeLocalReplanner replanner(ablation(DeInitialPopulation::Seeded, de, true));
  static RepetitionSeeds seeds;
  run_replans(state, replanner, seeds);
}

void BM_SparseAStarReplan(benchmark::State& state) {
  SparseAStarLocalReplanner astar;
  static RepetitionSeeds seeds;
  run_replans(state, astar, seeds);
}

void statistics(benchmark::internal::Benchmark* b) {
  b->Iterations(1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->ComputeStatistics("p50", [](const std::vector<double>& v) { return nearest_rank_quantile(v, 0.50); })
      ->ComputeStatistics("p90", [](const std::vector<double>& v) { return nearest_rank_quantile(v, 0.90); })
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return nearest_rank_quantile(v, 0.99); })
      ->ComputeStatistics("max", [](const std::vector<double>& v) { return nearest_rank_quantile(v, 1.0); })
      ->ReportAggregatesOnly(true);
}

/// The latency rows repeat one replan to give its distribution; bench/tools/smoke.sh
/// lowers the count with UAVPLAN_BENCH_REPETITIONS (never raises it) to run each briefly.
int repetitions(int normal) {
  if (const char* e = std::getenv("UAVPLAN_BENCH_REPETITIONS")) {
    const int n = std::atoi(e);
    if (n >= 1 && n < normal) return n;
  }
  return normal;
}

void latency(benchmark::internal::Benchmark* b) { statistics(b->Repetitions(repetitions(100))); }
void few(benchmark::internal::Benchmark* b) { statistics(b->Repetitions(repetitions(10))); }

BENCHMARK(BM_DeReplan)->Apply(latency);
BENCHMARK(BM_DeReplanNoPolish)->Apply(latency);
BENCHMARK(BM_SeedsAndPolishOnly)->Apply(latency);
BENCHMARK(BM_DeReplan1000Generations)->Apply(few);
BENCHMARK(BM_ShortEvolution)
    ->Args({40, 0, 600})
    ->Args({40, 10, 200})
    ->Args({40, 14, 0})
    ->Args({20, 20, 200})
    ->Args({20, 30, 0})
    ->Apply(latency);
BENCHMARK(BM_PaperAlgorithm1)->Apply(latency);
BENCHMARK(BM_DeOnlyUniformStart)->Apply(latency);
BENCHMARK(BM_JdeReplan)->Apply(latency);
BENCHMARK(BM_RandOneBinReplan)->Apply(latency);
BENCHMARK(BM_ShadeArchiveReplan)->Apply(latency);
BENCHMARK(BM_SparseAStarReplan)->Apply(latency);

}  // namespace

BENCHMARK_MAIN();
