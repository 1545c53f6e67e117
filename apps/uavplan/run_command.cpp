// `uavplan run`: plan the reference with a global planner, fly it in simulation with
// pop-up events and local replanning (SPEC §8), and write a run directory.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "decision_time_options.hpp"
#include "interruption.hpp"
#include "option_errors.hpp"
#include "run_directory.hpp"
#include "run_directory_export.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/local/local_replanner_factory.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/plot/run_directory_plot.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan::cli {

namespace {

struct RunOptions {
  std::string scenario;
  std::string global = "improved-sparse-astar";
  std::string local = "de";
  std::optional<std::uint64_t> seed;
  std::string out = "run";
  double time_step_s = 0.5;
  double local_budget_s = 10.0;
  double decision_budget_s = 0.0;
  DecisionTimeOptions decision_time;
  bool no_fallback = false;
  // Figures: `--plot` redraws from the finished directory (the same as `uavplan plot DIR`).
  bool plot = false;
  std::vector<std::string> export_formats;
};

void print_summary(const Scenario& scenario, const MissionRun& run, const std::filesystem::path& dir) {
  std::ostringstream out;
  char line[256];
  out << "scenario  " << scenario.name << "  (" << scenario.source << ")\n";
  for (const std::string& note : scenario.notes) out << "note      " << note << '\n';
  out << "methods   global " << run.global_planner << ", local " << run.local_replanner << ", seed " << run.seed
      << "\n";
  const auto& g = run.global;
  std::snprintf(
      line, sizeof line, "reference %s: %zu waypoints, %.2f km, J %.1f, exposure %.1f m, %.3f s, %zu nodes, %s\n",
      std::string(to_string(g.status)).c_str(), g.trajectory.size(), g.cost.length_m / 1000.0, g.cost.total,
      g.cost.exposure_m, g.stats.wall_time_s, g.stats.nodes_expanded,
      g.verdict.feasible() ? "feasible" : (std::to_string(g.verdict.violations.size()) + " violations").c_str());
  out << line;
  if (!run.flight) {
    out << "flight    not flown: " << g.reason << "\n";
  } else {
    const SimulationResult& f = *run.flight;
    for (const auto& d : f.detections) {
      std::snprintf(line, sizeof line, "detected  %s (%s, %s) at t = %.1f s, %.0f m away: %s%s\n", d.name.c_str(),
                    d.kind.c_str(), d.detection.c_str(), d.time_s, d.distance_m,
                    std::string(to_string(d.action)).c_str(),
                    d.no_reaction_distance ? " (no reaction distance: no continuation found, and no "
                                             "straight-then-full-rate-turn escape keeps clear of it)"
                                           : "");
      out << line;
    }
    for (const auto& r : f.replans) {
      std::snprintf(line, sizeof line,
                    "replan %zu  t = %.1f s (asked at %.1f s, budget %.0f ms), %zu attempt(s), %.1f ms (decision %.1f "
                    "ms%s), detour %.2f km (J %.1f): %s\n",
                    r.index, r.time_s, r.asked_s, 1000.0 * r.budget_s, r.attempts.size(), 1000.0 * r.latency_s,
                    1000.0 * r.decision_s, r.late ? ", late" : "", r.detour_cost.length_m / 1000.0, r.detour_cost.total,
                    r.accepted ? "accepted" : ("REJECTED: " + r.reason).c_str());
      out << line;
    }
    for (const auto& c : f.contingencies) {
      out << "safe      " << to_string(c.action) << " at t = " << std::lround(c.time_s) << " s: " << c.reason << "\n";
    }
    std::snprintf(line, sizeof line, "flight    %s after %.1f s: flown %.2f km, J %.1f, exposure %.1f m\n",
                  std::string(to_string(f.status)).c_str(), f.flight_time_s, f.flown_length_m / 1000.0,
                  f.flown_cost.total, f.flown_cost.exposure_m);
    out << line;
    std::snprintf(line, sizeof line, "verdict   flown path %s (min clearance %.1f m); final waypoints %s\n",
                  f.flown_verdict.feasible() ? "feasible" : "INFEASIBLE", f.flown_verdict.min_clearance_m,
                  f.final_waypoints_verdict.feasible() ? "feasible" : "INFEASIBLE");
    out << line;
    for (std::size_t i = 0; i < f.flown_verdict.violations.size() && i < 5; ++i) {
      const Violation& v = f.flown_verdict.violations[i];
      std::snprintf(line, sizeof line, "          %s at (%.0f, %.0f, %.0f) by %.3g\n",
                    std::string(to_string(v.kind)).c_str(), v.where.x(), v.where.y(), v.where.z(), v.amount);
      out << line;
    }
  }
  const bool safe_without_goal = !run.success() && run.flight && run.flight->safe();
  out << "result    "
      << (run.success()       ? "SUCCESS"
          : safe_without_goal ? "SAFE WITHOUT THE GOAL (exit 4)"
                              : "FAILURE")
      << "; files in " << dir.string() << "\n";
  std::cout << out.str();
}

int run_run(const RunOptions& options) {
  install_interrupt_handlers();
  MissionConfig config;
  config.global_planner = options.global;
  config.local_replanner = options.local;
  config.seed = options.seed;
  config.global_fallback = !options.no_fallback;
  config.simulation.time_step_s = options.time_step_s;
  config.simulation.local_time_budget_s = options.local_budget_s;
  config.simulation.decision_budget_s = options.decision_budget_s;
  apply_decision_time_options(options.decision_time, config.simulation);
  // Fail on a bad name before any work.
  (void)make_global_planner(options.global);
  naming_options({{"local_replanner", "--local"}}, [&] { (void)make_local_replanner(options.local); });
  check_export_formats(options.export_formats);
  if (!(options.time_step_s >= 0.01) || options.time_step_s > 10.0) {
    throw InputError("", "--time-step", "must be in [0.01, 10] seconds");
  }
  if (!(options.local_budget_s > 0.0)) throw InputError("", "--local-budget", "must be positive");
  if (!(options.decision_budget_s >= 0.0 && options.decision_budget_s <= 600.0)) {
    throw InputError("", "--decision-budget", "must be in [0, 600] s (0: none)");
  }

  const Mission mission(load_scenario_argument(options.scenario));
  const Scenario& scenario = mission.scenario();
  const std::string text = scenario_argument_text(options.scenario);
  const std::filesystem::path dir(options.out);
  // The run directory holds this run's files only: an earlier run's are removed now, and
  // an interrupted or failed run removes its own (docs/robustness.md).
  OwnedOutputs owned(dir,
                     {"reference.csv", "waypoints.csv", "path.csv", "trajectory.csv", "events.json", "metrics.json"});
  owned.own(run_directory_derived_files());
  own_scenario_copy(owned, dir, options.scenario);
  config.stop = interrupt_token();
  const MissionRun run = mission.fly(config);
  throw_if_interrupted();
  write_run_directory(dir, text, scenario, run);
  std::vector<std::filesystem::path> figures;
  if (options.plot) {
    const plot::FigureFormat png[] = {plot::FigureFormat::Png};
    figures = plot::plot_run_directory(dir, png);
  }
  if (!options.export_formats.empty()) {
    // waypoints.csv holds the final waypoints, or the reference when nothing was flown.
    const bool has_waypoints = run.flight ? !run.flight->final_waypoints.empty() : !run.global.trajectory.empty();
    if (has_waypoints) {
      export_run_directory(dir, options.export_formats, scenario);
    } else {
      std::cerr << "uavplan: warning: no waypoints, so no mission files were exported\n";
    }
  }
  owned.keep();
  print_summary(scenario, run, dir);
  for (const auto& file : figures) std::cout << "figure    " << file.string() << "\n";
  // SPEC §8.1: 0 the goal reached and the flown path feasible, 4 ended safely without it
  // (back at the start), 1 unsafe or infeasible (a hold with no way out included).
  if (run.success()) return 0;
  return run.flight && run.flight->safe() ? 4 : 1;
}

}  // namespace

void add_run_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run",
                                 "plan a reference trajectory, fly it in simulation with pop-up events and local "
                                 "replanning, and write a run directory (reference.csv, waypoints.csv, trajectory.csv, "
                                 "events.json, metrics.json, scenario.yaml)");
  cmd->add_option("SCENARIO", options->scenario, scenario_argument_help);
  std::string names;
  for (const auto& n : global_planner_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--global", options->global, "global planner: " + names + " (default: improved-sparse-astar)");
  cmd->add_option("--local", options->local,
                  "local replanner: de (default: the chord frame, then round the local sparse A*'s detour when it "
                  "fails or is dearer, the detour pulled taut), de-chord (the chord frame alone), de-lattice (both "
                  "frames always), de-paper (the paper's Algorithm 1 with Table 1: uniform start, DE/rand/1/bin, NP "
                  "40, F 0.6, CR 0.2, D 20, none of our additions), de-paper+seed, +polish, +shade, +rescue, "
                  "+finalists, +stall, +taut (the paper's DE with those of our additions, any together), "
                  "sparse-astar, none");
  cmd->add_option("--seed", options->seed, "seed of every random choice (default: the scenario's)");
  cmd->add_option("--out", options->out, "run directory to write (default: run)");
  cmd->add_option(
      "--time-step", options->time_step_s,
      "simulation step, seconds (default 0.5; a longer one is flown and recorded in sub-steps of at most 0.5 s)");
  cmd->add_option("--local-budget", options->local_budget_s,
                  "wall-clock cap of one local replanning call, seconds (default 10; counts bound DE's work "
                  "far below it, so results do not depend on the load; smaller values bound "
                  "latency harder but can cut DE short)");
  cmd->add_option("--decision-budget", options->decision_budget_s,
                  "wall-clock cap of one whole decision (every local call and the global fallback), seconds; "
                  "when spent the contingency (a hold, or the way back) answers (default 0: none)");
  add_decision_time_options(*cmd, options->decision_time);
  cmd->add_flag("--plot", options->plot, "also draw DIR/figures/{perspective,top,profile}.png (as `uavplan plot DIR`)");
  cmd->add_flag("--no-global-fallback", options->no_fallback,
                "do not fall back to a global re-plan when every local attempt fails");
  add_export_option(*cmd, options->export_formats);
  cmd->callback([options, &context] { context.exit_code = run_run(*options); });
}

}  // namespace uavplan::cli
