// `uavplan compare`: the paper's Table 2 (SPEC §9) — sparse A* (global and local) against
// improved sparse A* + the paper's DE and against improved sparse A* + our DE, on each
// scene, over several seeds; with --ablation, the paper's DE with each of our additions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "interruption.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/plot/mission_figures.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/reports/simulation_json.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan::cli {

namespace {

/// What the paper's Table 2 printed for a method (its scenes together, MATLAB on an
/// i7-9700K): convergence speed s / path length km / overall cost. Only A and B-paper are
/// the paper's methods; B and the ablation are ours, and have none.
struct PaperFigures {
  double time_s, length_km, cost;
};
constexpr PaperFigures paper_sparse_astar{21.97, 197.67, 247.39};
constexpr PaperFigures paper_combined{22.78, 156.52, 201.44};

struct Method {
  std::string label;
  std::string global;
  std::string local;
  std::optional<PaperFigures> paper;
};

const Method method_a{"A: sparse A* + sparse A*", "sparse-astar", "sparse-astar", paper_sparse_astar};
const Method method_b{"B: improved sparse A* + DE", "improved-sparse-astar", "de", std::nullopt};

std::vector<Method> table2_methods(bool ablation) {
  std::vector<Method> methods{
      method_a, {"B-paper: improved sparse A* + the paper's DE", "improved-sparse-astar", "de-paper", paper_combined}};
  if (ablation) {
    // One of our additions at a time on the paper's DE (docs/results.md); all of them
    // together are B.
    for (const char* addition : {"seed", "polish", "shade", "rescue", "finalists", "stall", "taut"}) {
      const std::string local = std::string("de-paper+") + addition;
      methods.push_back({"B-paper+" + std::string(addition) + ": improved sparse A* + " + local,
                         "improved-sparse-astar", local, std::nullopt});
    }
  }
  methods.push_back(method_b);
  return methods;
}

/// The default scenes: the built-in mountain and the urban file, found from the working
/// directory (the repository root) or from the source tree the program was built from.
std::vector<std::string> default_scenarios() {
  const std::filesystem::path urban = "scenarios/paper-urban.yaml";
  if (std::filesystem::is_regular_file(urban)) return {"-", urban.string()};
  throw InputError(urban.string(), "SCENARIO",
                   "not found from the working directory: run from the repository root or name the "
                   "scenario files");
}

struct CompareOptions {
  std::vector<std::string> scenarios;
  std::size_t seeds = 10;
  std::string out = "compare";
  bool plan_once = false;
  double global_budget_s = 60.0;
  double local_budget_s = 1.0;
  // Figures: DIR/<scene>-comparison.png, the first seed of each method side by side.
  bool plot = false;
  bool ablation = false;
  // Only the rows whose local replanner is named here (A's is sparse-astar); empty = all.
  std::vector<std::string> only;
};

/// Mean, standard deviation (population), min and max of a sample.
struct Spread {
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
  std::size_t n = 0;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / double(v.size()));
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

nlohmann::json to_json(const Spread& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}, {"n", s.n}};
}

std::string fmt(const Spread& s, double scale, int digits) {
  if (s.n == 0) return "-";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, s.mean * scale, digits, s.std * scale);
  return buf;
}

/// One row of Table 2: one method on one scene over the seeds.
struct Row {
  std::string scene;
  Method method;
  std::vector<nlohmann::json> runs;
  std::vector<double> plan_time_s, nodes, ref_length_m, ref_cost, final_length_m, final_cost, final_exposure_m,
      flown_length_m, flown_cost, replans, calls, fallbacks, latency_mean_s, latency_max_s, detour_cost;
  std::size_t flown_feasible = 0;  // goal reached and flown path passes the validator
  std::size_t final_feasible = 0;  // final waypoints pass the validator
  std::size_t reference_feasible = 0;
  std::size_t flights = 0;
  // Calls of the local replanner, and those whose detour the validator certified (the
  // simulator may still reject a certified detour on the spliced plan's checks).
  std::size_t local_calls = 0;
  std::size_t local_certified = 0;
};

void add_run(Row& row, const MissionRun& run) {
  const PlanResult& g = run.global;
  row.plan_time_s.push_back(g.stats.wall_time_s);
  row.nodes.push_back(double(g.stats.nodes_expanded));
  if (g.feasible()) ++row.reference_feasible;
  if (g.trajectory.size() >= 2) {
    row.ref_length_m.push_back(g.cost.length_m);
    row.ref_cost.push_back(g.cost.total);
  }
  nlohmann::json j = {{"seed", run.seed}, {"global", to_json(g)}, {"success", run.success()}};
  if (run.flight) {
    const SimulationResult& f = *run.flight;
    ++row.flights;
    row.final_length_m.push_back(f.final_waypoints_cost.length_m);
    row.final_cost.push_back(f.final_waypoints_cost.total);
    row.final_exposure_m.push_back(f.final_waypoints_cost.exposure_m);
    row.flown_length_m.push_back(f.flown_length_m);
    row.flown_cost.push_back(f.flown_cost.total);
    const ReplanStatistics st = replan_statistics(f);
    row.replans.push_back(double(st.events));
    row.calls.push_back(double(st.calls));
    row.fallbacks.push_back(double(st.global_fallbacks));
    for (const ReplanRecord& rec : f.replans) {
      if (rec.accepted) row.detour_cost.push_back(rec.detour_cost.total);
      for (const ReplanAttempt& a : rec.attempts) {
        if (a.global) continue;
        ++row.local_calls;
        if (a.status == "success") ++row.local_certified;
      }
    }
    if (st.events > 0) {
      row.latency_mean_s.push_back(st.latency_mean_s);
      row.latency_max_s.push_back(st.latency_max_s);
    }
    if (run.success()) ++row.flown_feasible;
    if (f.final_waypoints_verdict.feasible()) ++row.final_feasible;
    j["flight"] = simulation_summary_json(f);
    j["events"] = simulation_events_json(f);
  }
  row.runs.push_back(std::move(j));
}

nlohmann::json row_json(const Row& r, std::size_t seeds) {
  return {{"scene", r.scene},
          {"method", r.method.label},
          {"global_planner", r.method.global},
          {"local_replanner", r.method.local},
          {"seeds", seeds},
          {"planning_time_s", to_json(spread(r.plan_time_s))},
          {"nodes_expanded", to_json(spread(r.nodes))},
          {"reference_length_m", to_json(spread(r.ref_length_m))},
          {"reference_cost_j", to_json(spread(r.ref_cost))},
          {"final_length_m", to_json(spread(r.final_length_m))},
          {"final_cost_j", to_json(spread(r.final_cost))},
          {"final_exposure_m", to_json(spread(r.final_exposure_m))},
          {"flown_length_m", to_json(spread(r.flown_length_m))},
          {"flown_cost_j", to_json(spread(r.flown_cost))},
          {"replans", to_json(spread(r.replans))},
          {"replanner_calls", to_json(spread(r.calls))},
          {"global_fallbacks", to_json(spread(r.fallbacks))},
          {"detour_cost_j", to_json(spread(r.detour_cost))},
          {"replan_latency_mean_s", to_json(spread(r.latency_mean_s))},
          {"replan_latency_max_s", to_json(spread(r.latency_max_s))},
          {"reference_feasible", r.reference_feasible},
          {"final_waypoints_feasible", r.final_feasible},
          {"flown_feasible", r.flown_feasible},
          {"local_calls", r.local_calls},
          {"local_certified", r.local_certified},
          {"paper_table2", r.method.paper ? nlohmann::json{{"convergence_s", r.method.paper->time_s},
                                                           {"length_km", r.method.paper->length_km},
                                                           {"overall_cost", r.method.paper->cost}}
                                          : nlohmann::json(nullptr)},
          {"runs", r.runs}};
}

std::vector<std::string> header() {
  return {"scene",          "method",        "plan time s", "nodes",    "final length km", "final J",
          "exposure m",     "flown km",      "replans",     "calls",    "fallbacks",       "detour J",
          "replan ms mean", "replan ms max", "certified",   "feasible", "paper s / km / J"};
}

std::vector<std::string> cells(const Row& r, std::size_t seeds) {
  const Spread lat_max = spread(r.latency_max_s);
  char worst[64];
  std::snprintf(worst, sizeof worst, "%.1f", lat_max.max * 1000.0);
  char ok[64];
  std::snprintf(ok, sizeof ok, "%zu/%zu", r.flown_feasible, seeds);
  char certified[64];
  std::snprintf(certified, sizeof certified, "%zu/%zu", r.local_certified, r.local_calls);
  char paper[96] = "-";
  if (r.method.paper) {
    std::snprintf(paper, sizeof paper, "%.2f / %.2f / %.2f", r.method.paper->time_s, r.method.paper->length_km,
                  r.method.paper->cost);
  }
  return {r.scene,
          r.method.label,
          fmt(spread(r.plan_time_s), 1.0, 2),
          fmt(spread(r.nodes), 1.0, 0),
          fmt(spread(r.final_length_m), 1e-3, 2),
          fmt(spread(r.final_cost), 1.0, 0),
          fmt(spread(r.final_exposure_m), 1.0, 0),
          fmt(spread(r.flown_length_m), 1e-3, 2),
          fmt(spread(r.replans), 1.0, 1),
          fmt(spread(r.calls), 1.0, 1),
          fmt(spread(r.fallbacks), 1.0, 1),
          fmt(spread(r.detour_cost), 1.0, 0),
          fmt(spread(r.latency_mean_s), 1000.0, 1),
          lat_max.n ? std::string(worst) : "-",
          certified,
          ok,
          paper};
}

std::string markdown(const std::vector<Row>& rows, std::size_t seeds, const std::string& command) {
  std::ostringstream md;
  md << "# Table 2 reproduction\n\n";
  md << "Command: `" << command << "`\n\n";
  md << "Mean ± standard deviation over " << seeds
     << " seeds. Lengths and J are of the final waypoints "
        "(reference with detours spliced in), flown km is the simulated flight; replan latency is the "
        "wall time of all the replanning calls of one event (calls = replanner calls per flight: local "
        "attempts plus any global fallback; fallbacks = replans solved by the global planner after "
        "every local attempt failed; detour J = eq. 13 cost of each accepted detour); certified = local replanner "
        "calls whose "
        "detour the validator certified, of all local calls; feasible = goal reached and the flown path passes the "
        "validator against the final map; paper = the paper's own Table 2 for its two methods (both scenes together, "
        "MATLAB, units its own: convergence s / path length km / overall cost). Wall times depend on the machine and "
        "its load.\n\n";
  const auto h = header();
  md << "|";
  for (const auto& c : h) md << " " << c << " |";
  md << "\n|";
  for (std::size_t i = 0; i < h.size(); ++i) md << (i < 2 ? " --- |" : " ---: |");
  md << "\n";
  for (const Row& r : rows) {
    md << "|";
    for (const auto& c : cells(r, seeds)) md << " " << c << " |";
    md << "\n";
  }
  return md.str();
}

void print_table(const std::vector<Row>& rows, std::size_t seeds) {
  std::vector<std::vector<std::string>> table{header()};
  for (const Row& r : rows) table.push_back(cells(r, seeds));
  std::vector<std::size_t> width(table.front().size(), 0);
  // "±" is two bytes and one column.
  auto columns = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  for (const auto& row : table)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], columns(row[i]));
  std::ostringstream out;
  for (const auto& row : table) {
    for (std::size_t i = 0; i < row.size(); ++i) { out << row[i] << std::string(width[i] - columns(row[i]) + 2, ' '); }
    out << "\n";
  }
  std::cout << out.str();
}

int run_compare(const CompareOptions& options, const std::string& command) {
  install_interrupt_handlers();
  if (options.seeds == 0 || options.seeds > 1000) throw InputError("", "--seeds", "must be in [1, 1000]");
  if (!(options.global_budget_s > 0.0)) throw InputError("", "--global-budget", "must be positive");
  if (!(options.local_budget_s > 0.0)) throw InputError("", "--local-budget", "must be positive");
  const std::vector<std::string> names = options.scenarios.empty() ? default_scenarios() : options.scenarios;
  std::vector<Scenario> scenes;
  for (const auto& n : names) scenes.push_back(load_scenario_argument(n));  // all inputs checked first
  const std::filesystem::path dir(options.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "--out", "cannot create the output directory: " + ec.message());
  }
  OwnedOutputs owned(dir, {"compare.json", "compare.md"});
  for (const Scenario& scene : scenes) owned.own(scene.name + "-comparison.png");

  std::vector<Row> rows;
  bool all_ok = true;
  std::vector<Method> methods;
  for (Method& m : table2_methods(options.ablation || !options.only.empty())) {
    if (options.only.empty() || std::find(options.only.begin(), options.only.end(), m.local) != options.only.end()) {
      methods.push_back(std::move(m));
    }
  }
  for (const std::string& name : options.only) {
    if (std::none_of(methods.begin(), methods.end(), [&name](const Method& m) { return m.local == name; })) {
      throw InputError("", "--only", "no row has the local replanner '" + name + "'");
    }
  }
  for (const Scenario& scene : scenes) {
    const auto shared_map = shared_planning_map(scene);
    const EquivalentDigitalMap& map = *shared_map;
    // The figure sets the paper's baseline beside our method (A and B), as before B-paper.
    std::optional<MissionRun> plotted_a, plotted_b;
    for (const Method& method : methods) {
      Row row;
      row.scene = scene.name;
      row.method = method;
      MissionConfig config;
      config.global_planner = method.global;
      config.local_replanner = method.local;
      config.global_options.time_budget_s = options.global_budget_s;
      config.simulation.local_time_budget_s = options.local_budget_s;
      config.stop = interrupt_token();
      std::optional<PlanResult> once;
      for (std::size_t k = 0; k < options.seeds; ++k) {
        config.seed = scene.seed + k;
        if (!once || !options.plan_once) once = plan_reference(scene, map, config);
        throw_if_interrupted();
        const MissionRun run = fly_reference(scene, map, config, *once);
        throw_if_interrupted();
        if (options.plot && k == 0 && method.label == method_a.label) plotted_a = run;
        if (options.plot && k == 0 && method.label == method_b.label) plotted_b = run;
        all_ok = all_ok && run.success();
        add_run(row, run);
        std::cerr << "  " << scene.name << " / " << method.label << " / seed " << *config.seed << ": "
                  << (run.success() ? "ok" : "FAILED") << '\n';
      }
      rows.push_back(std::move(row));
    }
    if (plotted_a && plotted_b) {
      const auto figure = dir / (scene.name + "-comparison.png");
      plot::draw_mission_comparison(scene, *plotted_a, method_a.label, *plotted_b, method_b.label, figure);
      std::cout << "figure: " << figure.string() << '\n';
    }
  }

  nlohmann::json j = {{"command", command},
                      {"seeds", options.seeds},
                      {"plan_once", options.plan_once},
                      {"global_budget_s", options.global_budget_s},
                      {"local_budget_s", options.local_budget_s},
                      {"ablation", options.ablation},
                      {"rows", nlohmann::json::array()}};
  for (const Row& r : rows) j["rows"].push_back(row_json(r, options.seeds));
  write_file_atomically(dir / "compare.json", j.dump(2) + "\n");
  write_file_atomically(dir / "compare.md", markdown(rows, options.seeds, command));
  owned.keep();
  print_table(rows, options.seeds);
  std::cout << "files: " << (dir / "compare.json").string() << ", " << (dir / "compare.md").string() << '\n';
  return all_ok ? 0 : 1;
}

}  // namespace

void add_compare_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<CompareOptions>();
  auto* cmd =
      app.add_subcommand("compare",
                         "the paper's Table 2: sparse A* (global + local) against improved sparse A* + the paper's DE "
                         "(B-paper) and improved sparse A* + our DE (B), on each scene over several seeds; writes "
                         "DIR/compare.json and DIR/compare.md");
  cmd->add_option("SCENARIO", options->scenarios,
                  "scenario files or run directories ('-' = built-in paper mountain); default: the "
                  "built-in mountain and scenarios/paper-urban.yaml (run from the repository root)");
  cmd->add_option("--seeds", options->seeds, "number of seeds, from each scenario's seed on (default 10)");
  cmd->add_option("--out", options->out, "output directory (default: compare)");
  cmd->add_flag("--plan-once", options->plan_once,
                "plan each reference once per scene and method instead of once per seed (the global "
                "planners are deterministic; only their timing varies)");
  cmd->add_flag("--plot", options->plot,
                "also draw DIR/<scene>-comparison.png: methods A and B side by side (first seed)");
  cmd->add_flag("--ablation", options->ablation,
                "also the paper's DE with each of our additions alone (local replanners de-paper+seed, "
                "+polish, +shade, +rescue, +finalists, +stall), between B-paper and B");
  cmd->add_option("--only", options->only,
                  "fly only the rows whose local replanner is named (comma-separated: sparse-astar = A, "
                  "de-paper = B-paper, de = B, de-paper+seed ... = an ablation row), to measure one row again")
      ->delimiter(',');
  cmd->add_option("--global-budget", options->global_budget_s,
                  "wall-clock budget of one global plan, seconds (default 60)");
  cmd->add_option("--local-budget", options->local_budget_s,
                  "wall-clock cap of one local replanning call, seconds (default 1; DE usually stops "
                  "earlier on stall, so results do not depend on the load; smaller values bound "
                  "latency harder but can cut DE short)");
  cmd->callback([options, &context, cmd] {
    std::string command = "uavplan compare";
    for (const auto& s : options->scenarios) command += " " + s;
    command += " --seeds " + std::to_string(options->seeds);
    if (options->plan_once) command += " --plan-once";
    if (options->ablation) command += " --ablation";
    if (!options->only.empty()) {
      command += " --only ";
      for (std::size_t i = 0; i < options->only.size(); ++i) command += (i ? "," : "") + options->only[i];
    }
    if (options->local_budget_s != CompareOptions{}.local_budget_s) {
      char budget[32];
      std::snprintf(budget, sizeof budget, "%g", options->local_budget_s);
      command += std::string(" --local-budget ") + budget;
    }
    (void)cmd;
    context.exit_code = run_compare(*options, command);
  });
}

}  // namespace uavplan::cli
