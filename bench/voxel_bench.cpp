// The grid A* reference: every Moving AI voxel scenario of a map (checked against the
// listed optimal length; mismatches are a counter, never silent), and GridAStar on the
// paper mountain scene at a few resolutions.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "uavplan/cost/cost_model.hpp"
#include "uavplan/formats/moving_ai.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/grid_astar.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/search/voxel_astar.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

const std::string voxel_dir = std::string(UAVPLAN_SHARED_DATA_DIR) + "/voxel3d/";

struct VoxelSet {
  uavplan::VoxelMap map;
  uavplan::VoxelScenarioFile scenarios;
};

const VoxelSet& voxel_set(const std::string& name) {
  // Loaded once per map for the whole benchmark run (a DA1 read takes a moment).
  static const VoxelSet simple{uavplan::read_voxel_map(voxel_dir + "Simple.3dmap"),
                               uavplan::read_voxel_scenarios(voxel_dir + "Simple.3dmap.3dscen")};
  if (name == "Simple") return simple;
  static const VoxelSet complex{uavplan::read_voxel_map(voxel_dir + "Complex.3dmap"),
                                uavplan::read_voxel_scenarios(voxel_dir + "Complex.3dmap.3dscen")};
  if (name == "Complex") return complex;
  static const VoxelSet da1{uavplan::read_voxel_map(voxel_dir + "DA1.3dmap"),
                            uavplan::read_voxel_scenarios(voxel_dir + "DA1.3dmap.3dscen")};
  return da1;
}

/// One iteration solves every scenario of the map (range(0) = every n-th, 1 = all).
void BM_VoxelAllScenarios(benchmark::State& state, const std::string& name) {
  const VoxelSet& set = voxel_set(name);
  const auto stride = std::size_t(state.range(0));
  uavplan::VoxelAStar astar(set.map);
  std::size_t solved = 0, mismatched = 0, expanded = 0;
  for (auto _ : state) {
    solved = mismatched = expanded = 0;
    for (std::size_t i = 0; i < set.scenarios.problems.size(); i += stride) {
      const auto& p = set.scenarios.problems[i];
      const uavplan::VoxelPathResult r = astar.solve(p.start, p.goal);
      ++solved;
      expanded += r.stats.expanded;
      if (!r.found() || std::abs(r.length - p.optimal_length) > 1e-4) ++mismatched;
    }
    benchmark::DoNotOptimize(expanded);
  }
  state.counters["problems"] = double(solved);
  state.counters["mismatches"] = double(mismatched);
  state.counters["expanded_per_problem"] = double(expanded) / double(solved);
  state.counters["problems_per_s"] = benchmark::Counter(double(solved), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_CAPTURE(BM_VoxelAllScenarios, Simple, std::string("Simple"))
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VoxelAllScenarios, Complex, std::string("Complex"))
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VoxelAllScenarios, DA1, std::string("DA1"))->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

/// GridAStar on the built-in paper mountain scene; range(0) = horizontal cell, range(1)
/// = vertical cell, metres.
void BM_GridAStarPaperMountain(benchmark::State& state) {
  const uavplan::Scenario scene = uavplan::builtin_paper_mountain();
  const uavplan::EquivalentDigitalMap map = uavplan::planning_map(scene);
  const uavplan::TrajectoryValidator validator(map, scene.vehicle);
  const uavplan::CostModel cost(map, scene.cost);
  const uavplan::PlanningProblem problem{map,
                                         scene.vehicle,
                                         validator,
                                         cost,
                                         scene.start,
                                         scene.goal,
                                         scene.vehicle.resolved_max_range_m(scene.start, scene.goal)};
  uavplan::GridAStarOptions options;
  options.horizontal_cell_m = double(state.range(0));
  options.vertical_cell_m = double(state.range(1));
  uavplan::GridAStar planner(options);
  uavplan::PlanResult r;
  for (auto _ : state) {
    r = planner.plan(problem, {});
    // A pointer, not r.cost.total: with benchmark 1.7.1 and GCC 12 -O3, DoNotOptimize on
    // that double (the "+m,r" asm constraint) left garbage in it afterwards.
    benchmark::DoNotOptimize(r.trajectory.points.data());
  }
  state.counters["found"] = r.found() ? 1.0 : 0.0;
  state.counters["J"] = r.cost.total;
  state.counters["length_km"] = r.cost.length_m / 1000.0;
  state.counters["expanded"] = double(r.stats.nodes_expanded);
  state.counters["violations"] = double(r.verdict.violations.size());
  state.counters["clearance_violations"] = double(r.verdict.count(uavplan::ViolationKind::Clearance));
}

BENCHMARK(BM_GridAStarPaperMountain)
    ->Args({500, 100})
    ->Args({200, 50})
    ->Args({100, 50})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
