// Re-scores configurations of our sparse A* on the random start/goal pairs of a stored
// `uavplan bench peers --pairs` run (docs/performance.md, "Refined sparse A*"): the pairs
// are drawn again from the run's seed, ours replans each with the options given, and its
// J is divided by the best peer's J stored in the run's JSON. So a sweep over our options
// costs seconds instead of an OMPL run per configuration, and every configuration meets
// the same peer paths.
//
//   uavplan_pairs_sweep SCENARIO.yaml PAIRS.json [--weight W] [--climb-branches N]
//                       [--heading-branches N] [--relax 0|1] [--lazy 0|1] [--cell-z M]
//                       [--loose-range F] [--loose-range-always F]
//
// Defaults: the refined planner's options (--cell-z: the duplicate cell's height, metres). Prints the pairs over 1.02 x
// the peer, the ones only the peer solved, and one summary line: median and worst ratio, CPU time per plan (median,
// p99, mean), and in how many plans a search met the range and the second plan was kept.
// --loose-range F is the planner's loose_range_factor (1 = off): a second plan at F x the range only where a search
// of the first dropped a child by the range. --loose-range-always F (> 1), the experiment before it, switches that
// off and plans every pair again at F x its range outside the planner, keeping that path when it is cheaper and the
// validator certifies it against the true range (docs/performance.md, "Measured again with the last resorts").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "uavplan/core/input_error.hpp"
#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/planners/refined_sparse_astar.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/scenario/random_endpoints.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace {

using namespace uavplan;

// How the planner's reason starts when its second plan, at the loosened range, was kept.
constexpr std::string_view loose_reason = "planned again with l_max loosened";

constexpr const char* usage =
    "usage: uavplan_pairs_sweep SCENARIO.yaml PAIRS.json [--weight W] [--climb-branches N]\n"
    "                           [--heading-branches N] [--relax 0|1] [--lazy 0|1] [--cell-z M]\n"
    "                           [--loose-range F] [--loose-range-always F]\n";

double number(std::string_view flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) {
    throw InputError("", std::string(flag), "not a number: '" + std::string(text) + "'");
  }
  return v;
}

int branches(std::string_view flag, double v) {
  if (!(v >= 1.0 && v <= 63.0) || v != std::floor(v) || static_cast<int>(v) % 2 == 0) {
    throw InputError("", std::string(flag), "must be an odd whole number in [1, 63]");
  }
  return static_cast<int>(v);
}

bool switch_value(std::string_view flag, double v) {
  if (v != 0.0 && v != 1.0) throw InputError("", std::string(flag), "must be 0 or 1");
  return v == 1.0;
}

struct SweepOptions {
  ImprovedSparseAStarOptions planner = refined_sparse_astar_options();
  double loose_range_always = 1.0;  ///< 1: no plan outside the planner
};

SweepOptions parse_options(int argc, char** argv) {
  SweepOptions sweep;
  ImprovedSparseAStarOptions& o = sweep.planner;
  for (int i = 3; i < argc; i += 2) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) throw InputError("", std::string(flag), "needs a value");
    const double v = number(flag, argv[i + 1]);
    if (flag == "--weight") {
      if (!(v >= 1.0 && v <= 100.0)) throw InputError("", "--weight", "must be in [1, 100]");
      o.search.heuristic_weight = v;
    } else if (flag == "--climb-branches") {
      o.search.climb_branches = branches(flag, v);
    } else if (flag == "--heading-branches") {
      o.search.heading_branches = branches(flag, v);
    } else if (flag == "--relax") {
      o.shortcut = o.relax_waypoints = switch_value(flag, v);
    } else if (flag == "--lazy") {
      o.search.lazy_edge_checks = switch_value(flag, v);
    } else if (flag == "--cell-z") {
      if (!(v > 0.0 && v <= 1e5)) throw InputError("", "--cell-z", "must be in (0, 100000] m");
      o.search.cell_z_m = v;
    } else if (flag == "--loose-range") {
      if (!(v >= 1.0 && v <= 10.0)) throw InputError("", "--loose-range", "must be in [1, 10]");
      o.loose_range_factor = v;
    } else if (flag == "--loose-range-always") {
      if (!(v >= 1.0 && v <= 10.0)) throw InputError("", "--loose-range-always", "must be in [1, 10]");
      sweep.loose_range_always = v;
      o.loose_range_factor = 1.0;
    } else {
      throw InputError("", std::string(flag), "unknown option");
    }
  }
  return sweep;
}

/// The pair planned again with `factor` x its range, when that path is cheaper than `r` and
/// certified against the true range; `r` otherwise.
PlanResult with_loose_range(ImprovedSparseAStar& planner, const PlanningProblem& pb, double factor, PlanResult r) {
  if (!(factor > 1.0)) return r;
  PlanningProblem loose = pb;
  loose.max_range_m = factor * pb.max_range_m;
  PlanResult l = planner.plan(loose, {.time_budget_s = 60.0});
  if (!l.feasible() || (r.feasible() && !(l.cost.total < r.cost.total))) return r;
  const TrajectoryValidator& v = pb.validator;
  l.verdict = v.validate(v.path_of(l.trajectory.points), pb.max_range_m);
  return l.feasible() ? l : r;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

nlohmann::json read_pairs_run(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot be read");
  nlohmann::json run = nlohmann::json::parse(in, nullptr, false);
  if (run.is_discarded() || !run.is_object() || !run.contains("pairs") || !run["pairs"].is_array() ||
      !run.contains("seed") || !run["seed"].is_number_unsigned()) {
    throw InputError(file, "pairs", "not the JSON of `uavplan bench peers --pairs`");
  }
  for (const nlohmann::json& row : run["pairs"]) {
    if (!row.is_object()) throw InputError(file, "pairs", "a pair is not an object");
  }
  return run;
}

int run(int argc, char** argv) {
  if (argc >= 2 && (std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h")) {
    std::fputs(usage, stdout);
    return 0;
  }
  if (argc < 3) {
    std::fputs(usage, stderr);
    return 2;
  }
  const SweepOptions sweep = parse_options(argc, argv);
  const ImprovedSparseAStarOptions& options = sweep.planner;
  const Scenario scenario = load_scenario_file(argv[1]);
  const nlohmann::json stored = read_pairs_run(argv[2]);
  // The pairs are drawn again from the scenario's map: another scenario gives other pairs.
  const nlohmann::json name = stored.value("/scenario/name"_json_pointer, nlohmann::json());
  if (!name.is_string() || name.get<std::string>() != scenario.name) {
    throw InputError(argv[2], "scenario.name", "the run is not of scenario '" + scenario.name + "'");
  }
  const auto map = shared_planning_map(scenario);
  const TrajectoryValidator validator(*map, scenario.vehicle);
  const CostModel cost(*map, scenario.cost);
  const auto pairs =
      random_endpoint_pairs(*map, validator, scenario.vehicle,
                            {.count = stored["pairs"].size(), .seed = stored["seed"].get<std::uint64_t>()});
  ImprovedSparseAStar planner(options);
  std::vector<double> ratios, cpu;
  int only_peer = 0, range_met = 0, loose_kept = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const EndpointPair& p = pairs[i];
    const PlanningProblem pb{*map,
                             scenario.vehicle,
                             validator,
                             cost,
                             p.start,
                             p.goal,
                             scenario.vehicle.resolved_max_range_m(p.start, p.goal)};
    const std::clock_t c0 = std::clock();
    PlanResult first = planner.plan(pb, {.time_budget_s = 60.0});
    range_met += first.stats.nodes_range_pruned > 0 ? 1 : 0;
    if (first.reason.starts_with(loose_reason)) {
      ++loose_kept;
      std::printf("pair %zu: the loosened range's plan kept (%s)\n", i, first.reason.c_str());
    }
    const PlanResult r = with_loose_range(planner, pb, sweep.loose_range_always, std::move(first));
    cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
    const nlohmann::json peer = stored["pairs"][i].value("best_feasible_peer_J", nlohmann::json());
    if (!peer.is_number()) continue;
    if (!r.feasible()) {
      ++only_peer;
      std::printf("pair %zu: no feasible path (%s); the peer had J %.0f\n", i, r.reason.c_str(), peer.get<double>());
      continue;
    }
    ratios.push_back(r.cost.total / peer.get<double>());
    if (ratios.back() > 1.02) std::printf("pair %zu: ratio %.3f\n", i, ratios.back());
  }
  std::printf(
      "weight %.2f, climb branches %d, heading branches %d, shortcut and relax %d, lazy %d, loose range %.4g, "
      "always %.4g: %zu compared, %d only the peer solved; ratio median %.4f, worst %.4f; CPU per plan median %.4f s, "
      "p99 %.4f s, mean %.4f s; the range met in %d plans, the loosened plan kept in %d\n",
      options.search.heuristic_weight, options.search.climb_branches, options.search.heading_branches,
      options.relax_waypoints ? 1 : 0, options.search.lazy_edge_checks ? 1 : 0, options.loose_range_factor,
      sweep.loose_range_always, ratios.size(), only_peer, interpolated_quantile(ratios, 0.5),
      ratios.empty() ? std::nan("") : *std::max_element(ratios.begin(), ratios.end()), interpolated_quantile(cpu, 0.5),
      interpolated_quantile(cpu, 0.99), mean(cpu), range_met, loose_kept);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const uavplan::InputError& e) {
    std::fprintf(stderr, "uavplan_pairs_sweep: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // a malformed JSON value, options the planner refuses
    std::fprintf(stderr, "uavplan_pairs_sweep: %s\n", e.what());
    return 2;
  }
}
