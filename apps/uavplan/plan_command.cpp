// `uavplan plan`: one global plan (SPEC §6) on a scenario, written as a run directory
// (trajectory.csv, metrics.json, scenario.yaml) with a one-screen summary.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "interruption.hpp"
#include "run_directory.hpp"
#include "run_directory_export.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/formats/exported_mission.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::cli {

namespace {

constexpr std::size_t max_node_budget = 100'000'000;

struct PlanCommandOptions {
  std::string scenario;
  std::string planner = "improved-sparse-astar";
  std::string out;
  std::optional<double> time_budget_s;
  std::optional<std::size_t> node_budget;
  std::vector<std::string> export_formats;
};

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json metrics_json(const Scenario& scenario, const GlobalPlanner& planner, const PlannerOptions& options,
                            const PlanningProblem& problem, const PlanResult& result) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : planner.parameters()) params[name] = finite_or_null(value);
  return {{"command", "plan"},
          {"scenario", {{"name", scenario.name}, {"source", scenario.source}}},
          {"planner", {{"name", std::string(planner.name())}, {"parameters", params}}},
          {"options", {{"time_budget_s", options.time_budget_s}, {"node_budget", options.node_budget}}},
          {"problem",
           {{"start", {problem.start.x(), problem.start.y(), problem.start.z()}},
            {"goal", {problem.goal.x(), problem.goal.y(), problem.goal.z()}},
            {"max_range_m", problem.max_range_m}}},
          {"result", to_json(result)},
          {"feasible", result.feasible()}};
}

void print_summary(const Scenario& scenario, const GlobalPlanner& planner, const PlanningProblem& problem,
                   const PlanResult& r, const std::filesystem::path& dir) {
  std::ostringstream out;
  char line[320];
  out << "scenario  " << scenario.name << "  (" << scenario.source << ")\n";
  for (const std::string& note : scenario.notes) out << "note      " << note << '\n';
  std::snprintf(line, sizeof line, "problem   start (%.0f, %.0f, %.0f) -> goal (%.0f, %.0f, %.0f), l_max %.2f km\n",
                problem.start.x(), problem.start.y(), problem.start.z(), problem.goal.x(), problem.goal.y(),
                problem.goal.z(), problem.max_range_m / 1000.0);
  out << line;
  std::snprintf(line, sizeof line, "planner   %s: %s%s%s\n", std::string(planner.name()).c_str(),
                std::string(to_string(r.status)).c_str(), r.reason.empty() ? "" : ": ", r.reason.c_str());
  out << line;
  std::snprintf(line, sizeof line, "search    %.1f ms, %zu nodes expanded, %zu generated, open peak %zu\n",
                1000.0 * r.stats.wall_time_s, r.stats.nodes_expanded, r.stats.nodes_generated, r.stats.open_peak);
  out << line;
  if (r.found()) {
    std::snprintf(
        line, sizeof line, "path      %zu waypoints, %.2f km, J %.1f, exposure %.1f m, min clearance %.1f m\n",
        r.trajectory.size(), r.cost.length_m / 1000.0, r.cost.total, r.cost.exposure_m, r.verdict.min_clearance_m);
    out << line;
  }
  std::snprintf(line, sizeof line, "verdict   %s (%zu violations)\n", r.verdict.feasible() ? "feasible" : "INFEASIBLE",
                r.verdict.violations.size());
  out << line;
  for (std::size_t i = 0; i < r.verdict.violations.size() && i < 8; ++i) {
    const Violation& v = r.verdict.violations[i];
    std::snprintf(line, sizeof line, "          %s on segment %zu at (%.0f, %.0f, %.0f) by %.3g\n",
                  std::string(to_string(v.kind)).c_str(), v.segment, v.where.x(), v.where.y(), v.where.z(), v.amount);
    out << line;
  }
  if (r.verdict.violations.size() > 8) out << "          ... (all of them in metrics.json)\n";
  out << "result    " << (r.feasible() ? "SUCCESS" : "FAILURE") << "; files in " << dir.string() << "\n";
  std::cout << out.str();
}

int run_plan(const PlanCommandOptions& o) {
  install_interrupt_handlers();
  // Bad names and budgets fail before any work.
  std::unique_ptr<GlobalPlanner> planner = make_global_planner(o.planner);
  check_export_formats(o.export_formats);
  PlannerOptions options;
  if (o.time_budget_s) {
    if (!(*o.time_budget_s > 0.0) || !std::isfinite(*o.time_budget_s)) {
      throw InputError("", "--time-budget", "must be a positive number of seconds");
    }
    options.time_budget_s = *o.time_budget_s;
  }
  if (o.node_budget) {
    // The search keeps every generated node: the budget bounds its memory too.
    if (*o.node_budget == 0 || *o.node_budget > max_node_budget)
      throw InputError("", "--node-budget", "must be in [1, 100000000]");
    options.node_budget = *o.node_budget;
  }
  const Mission mission(load_scenario_argument(o.scenario));
  const Scenario& scenario = mission.scenario();
  const std::string text = scenario_argument_text(o.scenario);
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "--out",
                     "cannot create the output directory" + (ec ? ": " + ec.message() : std::string()));
  }
  // A plan directory holds one plan: files an earlier `run` or `plan` left here would
  // otherwise be read by plot and export as if they belonged to this plan; an interrupted
  // or failed plan removes its own (docs/robustness.md).
  OwnedOutputs owned(dir,
                     {"trajectory.csv", "path.csv", "metrics.json", "reference.csv", "waypoints.csv", "events.json"});
  owned.own(run_directory_derived_files());
  own_scenario_copy(owned, dir, o.scenario);
  options.stop = interrupt_token();
  const PlanningProblem problem = mission.problem();
  const PlanResult result = mission.plan(*planner, options);
  throw_if_interrupted();
  write_file_atomically(dir / "scenario.yaml", relocatable_scenario_text(text, scenario));
  write_trajectory_csv(dir / "trajectory.csv", result.trajectory);
  // The certified flyable path (fillets, pitch transitions) densified, for consumers that
  // need what is flown rather than waypoints.
  Trajectory flown_path;
  flown_path.points = result.path.densify(flyable_step_m);
  write_trajectory_csv(dir / "path.csv", flown_path);
  write_file_atomically(dir / "metrics.json",
                        metrics_json(scenario, *planner, options, problem, result).dump(2) + "\n");
  if (!o.export_formats.empty()) {
    if (result.trajectory.empty()) {
      std::cerr << "uavplan: warning: no trajectory, so no mission files were exported\n";
    } else {
      export_run_directory(dir, o.export_formats, scenario);
    }
  }
  owned.keep();
  print_summary(scenario, *planner, problem, result, dir);
  return result.feasible() ? 0 : 1;
}

}  // namespace

void add_plan_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<PlanCommandOptions>();
  std::string names;
  for (const auto& n : global_planner_names()) names += (names.empty() ? "" : ", ") + n;
  auto* cmd = app.add_subcommand("plan",
                                 "plan a global reference trajectory and write DIR/trajectory.csv, DIR/metrics.json "
                                 "and DIR/scenario.yaml; exit 0 when the plan is feasible, 1 when it is not");
  cmd->add_option("SCENARIO", o->scenario, scenario_argument_help);
  cmd->add_option("--planner", o->planner, "global planner: " + names + " (default improved-sparse-astar)");
  cmd->add_option("--out", o->out, "output directory (created if missing)")->required();
  cmd->add_option("--time-budget", o->time_budget_s, "wall-clock budget of the search, seconds (default 30)");
  cmd->add_option("--node-budget", o->node_budget, "most node expansions (default 20000000)");
  add_export_option(*cmd, o->export_formats);
  cmd->callback([o, &context] { context.exit_code = run_plan(*o); });
}

}  // namespace uavplan::cli
