// Scaling of global planning (issue 10, item 5; issue 34, item 4): the paper's mountain
// terrain stretched over squares of 50 to 500 km, planned on grids of 200 m to 16 m cells,
// up to 10^9 nodes a layer. Per case: the scenario's load (which builds the planning map),
// one improved sparse A* plan on the fresh map (so it pays for every tile it samples), its
// expansions, the process's peak resident memory over the case (VmHWM, reset at its start)
// and the share of the ground's and the floor's tiles the plan read. build:1 is the
// automatic build (where read above 2^20 nodes), build:0 the map built whole for
// comparison. Cases whose map would take more than the default memory budget
// (map_memory_budget.hpp) are refused by the map and reported as skipped.
// bench/tools/scaling_table.py turns the JSON output into the table and plot of
// docs/performance.md ("Scaling").
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/map/map_memory_budget.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

using namespace uavplan;

/// The paper mountain (SPEC §9) scaled to a side of `side_km`: the same relief, peaks and
/// start/goal placement, so only the size and the cell change between cases.
std::string stretched_mountain(double side_km, double cell_m) {
  const double k = side_km / 50.0;
  const auto m = [k](double paper_km) { return std::to_string(paper_km * 1000.0 * k); };
  std::string peaks;
  const double p[7][5] = {{10, 8, 1900, 4, 4},  {18, 16, 2300, 5, 3.5},   {26, 9, 2100, 4.5, 5}, {28, 22, 1800, 4, 4},
                          {15, 25, 1600, 5, 4}, {36, 13, 1700, 3.5, 4.5}, {22, 4, 1500, 4, 3}};
  for (const auto& q : p) {
    peaks += "    - {x_m: " + m(q[0]) + ", y_m: " + m(q[1]) + ", height_m: " + std::to_string(q[2]) +
             ", x_decay_m: " + m(q[3]) + ", y_decay_m: " + m(q[4]) + "}\n";
  }
  return "name: stretched-mountain\n"
         "map:\n"
         "  bounds: {x_min_m: 0, x_max_m: " +
         m(50) + ", y_min_m: 0, y_max_m: " + m(50) +
         "}\n"
         "  resolution_m: " +
         std::to_string(cell_m) +
         "\n"
         "  horizontal_unit_m: " +
         std::to_string(1000.0 * k) +
         "\n"
         "  base_terrain: {a: 1.0, b: 0.3, c: 0.6, d: 0.2, e: 0.4, f: 0.5, g: 0.35, scale_m: 120, offset: 2.5}\n"
         "  peaks:\n" +
         peaks +
         "vehicle: {speed_mps: 60, max_range_factor: 1.5, ceiling: {reference: above_datum, value_m: 1000}}\n"
         "start: {x_m: " +
         m(2) + ", y_m: " + m(2) +
         ", z_m: 600}\n"
         "goal: {x_m: " +
         m(35) + ", y_m: " + m(20) + ", z_m: 900}\n";
}

double heap_bytes() {
  const struct mallinfo2 info = mallinfo2();
  return double(info.uordblks) + double(info.hblkhd);
}

/// A field of /proc/self/status in MB (VmRSS, VmHWM: kB there), or 0 where there is none.
double status_mb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string key;
  double kb = 0.0;
  while (in >> key) {
    if (key == field + ":") {
      in >> kb;
      return kb / 1024.0;
    }
    in.ignore(4096, '\n');
  }
  return 0.0;
}

/// Resets the peak resident memory (VmHWM) to the current one, so that each case reports
/// its own peak (Linux: clear_refs 5).
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

MapSpec probe_spec(double side_km, double cell_m, FloorBuild build) {
  MapSpec probe;
  probe.bounds = MapBounds{0, side_km * 1000, 0, side_km * 1000};
  probe.resolution_m = cell_m;
  probe.floor_build = build;
  return probe;
}

void report_tiles(benchmark::State& state, const char* name,
                  const std::optional<EquivalentDigitalMap::TileCounts>& tiles) {
  // A grid built whole has every tile: 1.
  state.counters[name] = tiles ? double(tiles->filled) / double(tiles->total) : 1.0;
}

void BM_PlanScaling(benchmark::State& state) {
  const double side_km = double(state.range(0));
  const double cell_m = double(state.range(1));
  const FloorBuild build = state.range(2) ? FloorBuild::automatic : FloorBuild::whole;
  state.counters["nodes"] = HeightGrid::node_count(MapBounds{0, side_km * 1000, 0, side_km * 1000}, cell_m);
  const MapSpec probe = probe_spec(side_km, cell_m, build);
  if (map_grid_bytes(probe) > probe.memory_budget_bytes) {
    state.SkipWithError("grids over the default memory budget (refused by the map)");
    for (auto _ : state) {}
    return;
  }
  std::string text = stretched_mountain(side_km, cell_m);
  if (build == FloorBuild::whole) text.replace(text.find("  resolution_m:"), 0, "  floor_build: whole\n");
  reset_peak_rss();
  const double rss_before = status_mb("VmRSS"), heap_before = heap_bytes();
  // CPU time, like the plan's: the machines are shared. The loader builds the map (to
  // check the start and goal on it) and the scenario hands it on.
  const std::clock_t t0 = std::clock();
  const Scenario s = load_scenario_text(text, "stretched-mountain");
  const std::shared_ptr<const EquivalentDigitalMap> map = shared_planning_map(s);
  state.counters["map_build_s"] = double(std::clock() - t0) / CLOCKS_PER_SEC;
  // Address space: calloc's zeros of a grid filled where read are counted here but take
  // memory only where written (peak_rss_MB).
  state.counters["map_allocated_MB"] = (heap_bytes() - heap_before) / 1e6;
  const TrajectoryValidator validator(*map, s.vehicle);
  const CostModel cost(*map, s.cost);
  const PlanningProblem problem{
      *map, s.vehicle, validator, cost, s.start, s.goal, s.vehicle.resolved_max_range_m(s.start, s.goal)};
  ImprovedSparseAStar planner;
  PlannerOptions options;
  options.time_budget_s = 900.0;  // measured, not bounded: the 10^9-node case takes about a minute
  PlanResult r;
  for (auto _ : state) r = planner.plan(problem, options);
  if (!r.found()) {
    state.SkipWithError(r.reason.c_str());
    return;
  }
  state.counters["peak_rss_MB"] = status_mb("VmHWM");  // the process's, since the case began
  state.counters["rss_before_MB"] = rss_before;
  report_tiles(state, "ground_tiles_read", map->ground_tiles());
  report_tiles(state, "floor_tiles_read", map->floor_tiles());
  state.counters["expanded"] = double(r.stats.nodes_expanded);
  state.counters["expanded_per_s"] =
      benchmark::Counter(double(r.stats.nodes_expanded) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["length_km"] = r.cost.length_m / 1000.0;
  state.counters["feasible"] = r.verdict.feasible() ? 1.0 : 0.0;
}

// One plan a case, on the fresh map: a second plan would find its tiles sampled already.
// Map size at 100 m cells, then cell size on the 50 km square, then the 500 km square
// (10^8 to 10^9 nodes); build:0 is the same map built whole, where it fits the budget.
// The 500 km cases are for a quiet machine with the memory: run them by hand
// (docs/performance.md, "Scaling"); the CI smoke runs side_km:50/cell_m:200 alone.
BENCHMARK(BM_PlanScaling)
    ->ArgNames({"side_km", "cell_m", "build"})
    ->Args({50, 200, 1})
    ->Args({50, 100, 1})
    ->Args({100, 100, 1})
    ->Args({200, 100, 1})
    ->Args({50, 50, 1})
    ->Args({50, 25, 1})
    ->Args({100, 25, 1})
    ->Args({100, 25, 0})
    ->Args({200, 25, 1})
    ->Args({500, 100, 1})
    ->Args({500, 50, 1})
    ->Args({500, 25, 1})
    ->Args({500, 16, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
