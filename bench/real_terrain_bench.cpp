// Large real-ground areas (issue 9): a 100 km x 100 km area at 30 m cells over a
// synthetic 1-arc-second raster written once to a temporary GeoTIFF (about 3,420 x 3,420
// samples, 47 MB). Measured: loading the scenario (raster read, resampling, the loader's
// consistency map), building the planning map, one global plan across the area, and the
// whole flight. Counters: grid nodes and the process's peak resident memory.
// And loading scenarios/real-finland.yaml at 100 m cells (issue 34: the raster read and
// resampled onto 751 x 5,401 nodes, most of `uavplan plan`'s time there).
#include <benchmark/benchmark.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavplan/planners/improved_sparse_astar.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/sim/mission_runner.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

using namespace uavplan;
namespace fs = std::filesystem;

constexpr double arc_second = 1.0 / 3600.0;

/// Rolling hills (150-750 m) with ridges, over 0.05-0.95 N, 10.05-10.95 E.
const fs::path& raster() {
  static const fs::path file = [] {
    const fs::path f = fs::temp_directory_path() / ("uavplan-bench-100km-" + std::to_string(::getpid()) + ".tif");
    GDALAllRegister();
    const int n = 3420;
    GDALDataset* ds =
        GetGDALDriverManager()->GetDriverByName("GTiff")->Create(f.c_str(), n, n, 1, GDT_Float32, nullptr);
    double gt[6] = {10.025, arc_second, 0.0, 0.975, 0.0, -arc_second};
    ds->SetGeoTransform(gt);
    OGRSpatialReference wgs84;
    wgs84.importFromEPSG(4326);
    ds->SetSpatialRef(&wgs84);
    std::vector<float> row(n);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double x = c * 30.9, y = r * 30.9;
        row[std::size_t(c)] = float(450.0 + 200.0 * std::sin(x / 7000.0) * std::cos(y / 9000.0) +
                                    100.0 * std::sin((x + 2.0 * y) / 2300.0));
      }
      if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, r, n, 1, row.data(), n, 1, GDT_Float32, 0, 0, nullptr) !=
          CE_None) {
        throw std::runtime_error("cannot write the benchmark raster");
      }
    }
    GDALClose(ds);
    std::atexit(
        [] { fs::remove(fs::temp_directory_path() / ("uavplan-bench-100km-" + std::to_string(::getpid()) + ".tif")); });
    return f;
  }();
  return file;
}

std::string scenario_text() {
  return "name: synthetic-100km\n"
         "geo_origin: {latitude_deg: 0.5, longitude_deg: 10.5, altitude_m: 0}\n"
         "map:\n"
         "  bounds: {x_min_m: -50000, x_max_m: 50000, y_min_m: -50000, y_max_m: 50000}\n"
         "  resolution_m: 30\n"
         "  elevation: {file: " +
         raster().string() +
         "}\n"
         "vehicle: {speed_mps: 60, ceiling: {reference: above_datum, value_m: 1300}, max_range_factor: 1.5}\n"
         "start: {x_m: -45000, y_m: -45000, z_m: 900}\n"
         "goal: {x_m: 45000, y_m: 45000, z_m: 900}\n";
}

void report_memory(benchmark::State& state) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MB"] = double(usage.ru_maxrss) / 1024.0;
}

void BM_Load100kmScenario(benchmark::State& state) {
  const std::string text = scenario_text();
  for (auto _ : state) {
    Scenario s = load_scenario_text(text, "synthetic-100km.yaml");
    benchmark::DoNotOptimize(s.map.elevation.get());
  }
  state.counters["nodes"] = HeightGrid::node_count(MapBounds{-50000, 50000, -50000, 50000}, 30.0);
  report_memory(state);
}

/// scenarios/real-finland.yaml with map.resolution_m set to `cells_m`.
std::string real_finland_text(int cells_m) {
  std::ifstream in(std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/real-finland.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string::size_type at = text.find("\n  resolution_m: ");
  if (at == std::string::npos) throw std::runtime_error("scenarios/real-finland.yaml has no map.resolution_m");
  text.replace(at, text.find('\n', at + 1) - at, "\n  resolution_m: " + std::to_string(cells_m));
  return text;
}

void BM_LoadRealFinlandAt100m(benchmark::State& state) {
  const std::string text = real_finland_text(100);
  const std::string scenarios = std::string(UAVPLAN_SOURCE_DIR) + "/scenarios/";
  std::size_t nodes = 0;
  for (auto _ : state) {
    const Scenario s = load_scenario_text(text, "real-finland-100m.yaml", scenarios);
    nodes = s.map.elevation->grid().columns() * s.map.elevation->grid().rows();
  }
  state.counters["nodes"] = double(nodes);
  report_memory(state);
}

const Scenario& scenario() {
  static const Scenario s = load_scenario_text(scenario_text(), "synthetic-100km.yaml");
  return s;
}

void BM_Build100kmPlanningMap(benchmark::State& state) {
  const Scenario& s = scenario();  // loaded outside the timing
  for (auto _ : state) {
    const EquivalentDigitalMap map = planning_map(s);
    benchmark::DoNotOptimize(map.floor_grid().rows());
  }
  report_memory(state);
}

void BM_Plan100km(benchmark::State& state) {
  const Scenario& s = scenario();
  const EquivalentDigitalMap map = planning_map(s);
  const TrajectoryValidator validator(map, s.vehicle);
  const CostModel cost(map, s.cost);
  const PlanningProblem problem{
      map, s.vehicle, validator, cost, s.start, s.goal, s.vehicle.resolved_max_range_m(s.start, s.goal)};
  ImprovedSparseAStar planner;
  PlanResult r;
  for (auto _ : state) r = planner.plan(problem, {});
  if (!r.found()) {
    state.SkipWithError(r.reason.c_str());
    return;
  }
  state.counters["length_km"] = r.cost.length_m / 1000.0;
  state.counters["feasible"] = r.verdict.feasible() ? 1.0 : 0.0;
  state.counters["expanded"] = double(r.stats.nodes_expanded);
  report_memory(state);
}

void BM_Fly100km(benchmark::State& state) {
  const Scenario& s = scenario();
  MissionRun run;
  for (auto _ : state) run = run_mission(s, {});
  state.counters["success"] = run.success() ? 1.0 : 0.0;
  report_memory(state);
}

BENCHMARK(BM_Load100kmScenario)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_LoadRealFinlandAt100m)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_Build100kmPlanningMap)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Plan100km)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fly100km)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
