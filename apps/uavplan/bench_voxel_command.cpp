// `uavplan bench-voxel FILE.3dscen|FILE.scen`: solves Moving AI benchmark problems with the
// grid A* core and reports how many optimal lengths it reproduces, and how fast.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "uavplan/core/deadline.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/moving_ai.hpp"
#include "uavplan/search/voxel_astar.hpp"

namespace uavplan::cli {

namespace {

struct BenchVoxelArgs {
  std::string scenario_path;
  std::string map_path;
  std::size_t limit = 0;
  std::size_t stride = 1;
  double tolerance = 1e-4;
};

struct Problem {
  LatticeCell start;
  LatticeCell goal;
  double optimal;
  std::size_t line;
};

/// The map and problems of a .3dscen (voxel) or .scen (2D grid) file. The map is found
/// next to the scenario file by the name the file gives, unless --map says otherwise.
VoxelMap load(const BenchVoxelArgs& a, std::vector<Problem>& problems) {
  const std::filesystem::path scen(a.scenario_path);
  const std::filesystem::path dir = scen.parent_path();
  if (scen.extension() == ".3dscen") {
    const VoxelScenarioFile file = read_voxel_scenarios(scen);
    const std::filesystem::path map_file = a.map_path.empty() ? dir / file.map_name : std::filesystem::path(a.map_path);
    VoxelMap map = read_voxel_map(map_file);
    check_problems_fit_map(file, map, scen.string());
    for (const auto& p : file.problems) problems.push_back({p.start, p.goal, p.optimal_length, p.line});
    return map;
  }
  if (scen.extension() == ".scen") {
    const std::vector<GridBenchmarkProblem> file = read_grid_scenarios_2d(scen);
    std::filesystem::path map_file = a.map_path;
    if (map_file.empty()) {
      if (file.empty()) throw InputError(scen.string(), "", "no problems, so no map name");
      map_file = dir / std::filesystem::path(file.front().map_path).filename();
    }
    VoxelMap map = read_grid_map_2d(map_file);
    for (const auto& p : file) {
      for (const LatticeCell* c : {&p.start, &p.goal}) {
        if (map.blocked(c->x, c->y, c->z)) {
          throw InputError(scen.string(), "line " + std::to_string(p.line),
                           "start or goal is outside the map or blocked");
        }
      }
      problems.push_back({p.start, p.goal, p.optimal_length, p.line});
    }
    return map;
  }
  throw InputError(a.scenario_path, "", "expected a .3dscen or .scen file");
}

int run_bench_voxel(const BenchVoxelArgs& a) {
  std::vector<Problem> problems;
  const VoxelMap map = load(a, problems);
  std::printf("map %d x %d x %d, %zu blocked voxels; %zu problems in %s\n", map.size_x(), map.size_y(), map.size_z(),
              map.blocked_count(), problems.size(), a.scenario_path.c_str());
  VoxelAStar astar(map);
  std::size_t total = 0, matched = 0, expanded = 0, reported = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < problems.size(); i += a.stride) {
    if (a.limit != 0 && total == a.limit) break;
    const Problem& p = problems[i];
    const VoxelPathResult r = astar.solve(p.start, p.goal);
    ++total;
    expanded += r.stats.expanded;
    if (r.found() && std::abs(r.length - p.optimal) <= a.tolerance) {
      ++matched;
    } else if (reported++ < 10) {
      std::printf("  mismatch at line %zu: optimal %.8f, found %.8f\n", p.line, p.optimal, r.length);
    }
  }
  const double seconds = seconds_since(t0);
  std::printf(
      "matched %zu/%zu (tolerance %g) in %.3f s: %.3f ms per problem, %.0f expansions "
      "per problem\n",
      matched, total, a.tolerance, seconds, total ? 1e3 * seconds / double(total) : 0.0,
      total ? double(expanded) / double(total) : 0.0);
  return matched == total ? 0 : 1;
}

}  // namespace

void add_bench_voxel_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<BenchVoxelArgs>();
  auto* cmd = app.add_subcommand("bench-voxel",
                                 "solve Moving AI benchmark problems (.3dscen voxel or .scen 2D grid) with grid A* and "
                                 "report how many optimal lengths match; exit 1 on any mismatch");
  cmd->add_option("SCENARIOS", args->scenario_path, "a .3dscen or .scen file")->required();
  cmd->add_option("--map", args->map_path, "the map file (default: the name the scenario file gives, next to it)");
  cmd->add_option("--limit", args->limit, "solve at most N problems (0 = all)");
  cmd->add_option("--stride", args->stride, "solve every K-th problem (spread over buckets)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance", args->tolerance, "largest accepted length difference")->check(CLI::NonNegativeNumber);
  cmd->callback([args, &context] { context.exit_code = run_bench_voxel(*args); });
}

}  // namespace uavplan::cli
