// `uavplan campaign [SCENARIO]`: seeded random pop-up events along the scene's reference,
// each flown with each local replanner; every flight classified safe, unavoidable or
// unsafe (docs/safety.md). Exit 0 when no flight is unsafe, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "decision_time_options.hpp"
#include "interruption.hpp"
#include "option_errors.hpp"
#include "run_directory.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/core/round_trip_number.hpp"
#include "uavplan/core/sample_quantile.hpp"
#include "uavplan/planners/planner_factory.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"
#include "uavplan/scenario_io/scenario_with_events.hpp"
#include "uavplan/sim/campaign.hpp"

namespace uavplan::cli {

namespace {

struct CampaignCliOptions {
  std::string scenario;
  std::size_t events = 200;
  std::uint64_t seed = 1;
  std::string local = "de,sparse-astar";
  std::string global = "improved-sparse-astar";
  std::string out = "campaign";
  std::string mix = "single";
  std::size_t jobs = 1;
  double local_budget_s = 10.0;
  double decision_budget_s = 0.0;
  DecisionTimeOptions decision_time;
  std::vector<std::size_t> only;
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// One method's line of the table.
struct Tally {
  std::size_t flights = 0, affected = 0, safe = 0, goal = 0, hold = 0, returned = 0, unavoidable = 0, unsafe = 0;
  std::vector<double> latency_s, local_attempt_s, decision_s, detour_cost;
  /// Per affected flight, its slowest replan decision; per flight that retried from a
  /// hold, its slowest retry.
  std::vector<double> replan_decision_s, hold_retry_s;
  /// Per affected flight, its replan decision of the most thread CPU time.
  std::vector<double> replan_decision_cpu_s;
  std::size_t late_decisions = 0;
};

Tally tally(const std::vector<CampaignFlight>& flights, const std::string& method) {
  Tally t;
  for (const CampaignFlight& f : flights) {
    if (f.local_replanner != method) continue;
    ++t.flights;
    if (f.affected) {
      ++t.affected;
      t.latency_s.push_back(f.latency_max_s);
      t.local_attempt_s.push_back(f.local_attempt_max_s);
      t.decision_s.push_back(f.decision_max_s);
      if (f.replans > 0) t.replan_decision_s.push_back(f.replan_decision_max_s);
      if (f.replans > 0) t.replan_decision_cpu_s.push_back(f.replan_decision_cpu_max_s);
    }
    if (f.hold_retry_decision_max_s > 0.0) t.hold_retry_s.push_back(f.hold_retry_decision_max_s);
    t.late_decisions += f.late_decisions;
    if (f.accepted_replans > 0) t.detour_cost.push_back(f.detour_cost);
    switch (f.outcome) {
      case CampaignOutcome::Safe:
        ++t.safe;
        if (f.status == MissionStatus::GoalReached) ++t.goal;
        if (f.status == MissionStatus::Holding) ++t.hold;
        if (f.status == MissionStatus::ReturnedToStart) ++t.returned;
        break;
      case CampaignOutcome::Unavoidable: ++t.unavoidable; break;
      case CampaignOutcome::Unsafe: ++t.unsafe; break;
    }
  }
  return t;
}

/// 0 when no flight was affected (no replan, no latency): the table's and the JSON's zero.
double quantile_or_zero(const std::vector<double>& v, double q) {
  return v.empty() ? 0.0 : interpolated_quantile(v, q);
}
double latency_quantile(const Tally& t, double q) { return quantile_or_zero(t.latency_s, q); }
double largest(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

nlohmann::json to_json(const Tally& t) {
  double sum = 0.0;
  for (double c : t.detour_cost) sum += c;
  return {{"flights", t.flights},
          {"affected", t.affected},
          {"safe", t.safe},
          {"safe_goal_reached", t.goal},
          {"safe_holding", t.hold},
          {"safe_returned", t.returned},
          {"unavoidable", t.unavoidable},
          {"unsafe", t.unsafe},
          {"replan_latency_p50_s", latency_quantile(t, 0.5)},
          {"replan_latency_p99_s", latency_quantile(t, 0.99)},
          {"replan_latency_max_s", largest(t.latency_s)},
          {"local_attempt_max_s", largest(t.local_attempt_s)},
          {"decision_p99_s", quantile_or_zero(t.decision_s, 0.99)},
          {"decision_max_s", largest(t.decision_s)},
          {"replan_decision_p50_s", quantile_or_zero(t.replan_decision_s, 0.5)},
          {"replan_decision_p99_s", quantile_or_zero(t.replan_decision_s, 0.99)},
          {"replan_decision_max_s", largest(t.replan_decision_s)},
          {"replan_decision_cpu_p50_s", quantile_or_zero(t.replan_decision_cpu_s, 0.5)},
          {"replan_decision_cpu_p99_s", quantile_or_zero(t.replan_decision_cpu_s, 0.99)},
          {"replan_decision_cpu_max_s", largest(t.replan_decision_cpu_s)},
          {"late_replan_decisions", t.late_decisions},
          {"hold_retry_flights", t.hold_retry_s.size()},
          {"hold_retry_decision_p99_s", quantile_or_zero(t.hold_retry_s, 0.99)},
          {"hold_retry_decision_max_s", largest(t.hold_retry_s)},
          {"detour_cost_mean", t.detour_cost.empty() ? 0.0 : sum / double(t.detour_cost.size())}};
}

nlohmann::json to_json(const PopUpEvent& event) {
  nlohmann::json e = {{"name", event.name},
                      {"appear_time_s", event.appear_time_s},
                      {"detection", event.detection == PopUpEvent::Detection::Sensor ? "sensor" : "broadcast"}};
  if (event.threat) {
    e["threat"] = {{"x_m", event.threat->x_m},
                   {"y_m", event.threat->y_m},
                   {"alpha", event.threat->alpha},
                   {"c", event.threat->c},
                   {"d", event.threat->d}};
  } else if (event.no_fly_zone && event.no_fly_zone->shape == NoFlyZone::Shape::Circle) {
    e["no_fly_zone"] = {{"x_m", event.no_fly_zone->centre.x()},
                        {"y_m", event.no_fly_zone->centre.y()},
                        {"radius_m", event.no_fly_zone->radius_m}};
  } else if (event.no_fly_zone) {
    nlohmann::json ring = nlohmann::json::array();
    for (const Vec2& q : event.no_fly_zone->polygon) ring.push_back({q.x(), q.y()});
    e["no_fly_zone"] = {{"polygon", ring}};
  }
  return e;
}

nlohmann::json to_json(const CampaignFlight& f) {
  nlohmann::json setup = nlohmann::json::array();
  for (const PopUpEvent& s : f.setup) setup.push_back(to_json(s));
  return {{"event_index", f.event_index},
          {"event", to_json(f.event)},
          {"setup", setup},
          {"local_replanner", f.local_replanner},
          {"outcome", std::string(to_string(f.outcome))},
          {"status", std::string(to_string(f.status))},
          {"reason", f.reason},
          {"contingency", f.contingency},
          {"affected", f.affected},
          {"detection_distance_m", f.detection_distance_m},
          {"no_reaction_distance", f.no_reaction_distance},
          {"replans", f.replans},
          {"accepted_replans", f.accepted_replans},
          {"replan_latency_max_s", f.latency_max_s},
          {"local_attempt_max_s", f.local_attempt_max_s},
          {"decision_max_s", f.decision_max_s},
          {"replan_decision_max_s", f.replan_decision_max_s},
          {"replan_decision_cpu_max_s", f.replan_decision_cpu_max_s},
          {"hold_retry_decision_max_s", f.hold_retry_decision_max_s},
          {"late_decisions", f.late_decisions},
          {"detour_cost", f.detour_cost},
          {"flown_cost", f.flown_cost},
          {"flown_violations", f.flown_violations},
          {"first_violation", f.first_violation},
          {"max_cross_track_m", f.max_cross_track_m}};
}

std::vector<std::string> row(const std::string& method, const Tally& t) {
  char buf[16][64];
  std::snprintf(buf[0], 64, "%zu", t.flights);
  std::snprintf(buf[1], 64, "%zu", t.affected);
  std::snprintf(buf[2], 64, "%zu (%zu goal, %zu hold, %zu return)", t.safe, t.goal, t.hold, t.returned);
  std::snprintf(buf[3], 64, "%zu", t.unavoidable);
  std::snprintf(buf[4], 64, "%zu", t.unsafe);
  std::snprintf(buf[5], 64, "%.1f / %.1f", latency_quantile(t, 0.5) * 1e3, latency_quantile(t, 0.99) * 1e3);
  double sum = 0.0;
  for (double c : t.detour_cost) sum += c;
  std::snprintf(buf[6], 64, "%.0f", t.detour_cost.empty() ? 0.0 : sum / double(t.detour_cost.size()));
  std::snprintf(buf[7], 64, "%.1f", 1e3 * largest(t.local_attempt_s));
  std::snprintf(buf[8], 64, "%.1f / %.1f / %.1f", 1e3 * quantile_or_zero(t.replan_decision_s, 0.5),
                1e3 * quantile_or_zero(t.replan_decision_s, 0.99), 1e3 * largest(t.replan_decision_s));
  std::snprintf(buf[9], 64, "%zu", t.late_decisions);
  std::snprintf(buf[10], 64, "%.1f", 1e3 * largest(t.hold_retry_s));
  std::snprintf(buf[11], 64, "%.1f / %.1f / %.1f", 1e3 * quantile_or_zero(t.replan_decision_cpu_s, 0.5),
                1e3 * quantile_or_zero(t.replan_decision_cpu_s, 0.99), 1e3 * largest(t.replan_decision_cpu_s));
  return {method, buf[0], buf[1], buf[2], buf[3], buf[4], buf[5], buf[6], buf[7], buf[8], buf[9], buf[10], buf[11]};
}

const std::vector<std::string> campaign_columns{"local",
                                                "flights",
                                                "affected",
                                                "safe",
                                                "unavoidable",
                                                "unsafe",
                                                "replan ms p50 / p99",
                                                "detour J mean",
                                                "slowest local call ms",
                                                "replan decision ms p50 / p99 / max",
                                                "late decisions",
                                                "hold retry ms max",
                                                "replan decision CPU ms p50 / p99 / max"};

std::string event_file_name(std::size_t event) { return "event-" + std::to_string(event) + ".yaml"; }

/// What flies one local replanner's flight of an event file as the campaign flew it.
std::string run_command_of(const CampaignCliOptions& o, const std::filesystem::path& file, const std::string& local) {
  std::string command = "uavplan run " + file.string() + " --local " + local;
  if (o.global != CampaignCliOptions{}.global) command += " --global " + o.global;
  if (o.local_budget_s != CampaignCliOptions{}.local_budget_s) {
    command += " --local-budget " + round_trip_number(o.local_budget_s);
  }
  if (o.decision_budget_s != CampaignCliOptions{}.decision_budget_s) {
    command += " --decision-budget " + round_trip_number(o.decision_budget_s);
  }
  return command + decision_time_arguments(o.decision_time);
}

/// DIR/event-N.yaml for each --only event: the scenario with that event alone and the
/// flight's seed, which `uavplan run` flies as the campaign did. Returns a line per file
/// for the summary.
std::vector<std::string> write_event_scenarios(const CampaignCliOptions& o, const std::vector<std::string>& methods,
                                               const std::string& command, const Scenario& scenario,
                                               const std::string& text, const CampaignResult& result,
                                               const std::filesystem::path& dir) {
  std::vector<std::string> lines;
  const std::string relocatable = relocatable_scenario_text(text, scenario);
  for (const std::size_t e : o.only) {
    const Scenario one = campaign_event_scenario(scenario, result.events, e, o.seed, result.setups);
    const std::filesystem::path file = dir / event_file_name(e);
    std::string comment = "Event " + std::to_string(e) + " of `" + command + "`, alone, with the flight's seed.\n" +
                          "Written by uavplan campaign --only; fly it as the campaign did with:\n";
    for (const std::string& local : methods) comment += "  " + run_command_of(o, file, local) + "\n";
    write_file_atomically(file, scenario_text_with_events(relocatable, scenario.source, one.events, one.seed, comment));
    lines.push_back("event " + std::to_string(e) + ": " + file.string() + " (" +
                    run_command_of(o, file, methods.front()) + ")");
  }
  return lines;
}

void run(const CampaignCliOptions& o, const std::string& command, CommandContext& context) {
  install_interrupt_handlers();
  if (o.events == 0 || o.events > 100000) throw InputError("", "--events", "must be in [1, 100000]");
  if (o.jobs == 0 || o.jobs > 64) throw InputError("", "--jobs", "must be in [1, 64]");
  if (!(o.local_budget_s > 0.0 && o.local_budget_s <= 60.0))
    throw InputError("", "--local-budget", "must be in (0, 60] s");
  if (!(o.decision_budget_s >= 0.0 && o.decision_budget_s <= 600.0)) {
    throw InputError("", "--decision-budget", "must be in [0, 600] s (0: none)");
  }
  SimulationOptions simulation;
  apply_decision_time_options(o.decision_time, simulation);
  if (const auto why = only_events_problem(o.only, o.events)) throw InputError("", "--only", *why);
  const std::vector<std::string> methods = split(o.local);
  if (methods.empty()) throw InputError("", "--local", "name at least one local replanner");
  for (const std::string& m : methods) {
    if (m == "none") throw InputError("", "--local", "'none' never replans: a campaign compares replanners");
  }
  try {
    (void)make_global_planner(o.global);  // an unknown name fails before any work
  } catch (const InputError& e) { throw InputError("", "--global", e.reason()); }
  const Scenario scenario = load_scenario_argument(o.scenario);
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "--out", "cannot create the output directory: " + ec.message());
  }
  CampaignOptions options;
  options.events = o.events;
  options.seed = o.seed;
  options.local_replanners = methods;
  options.jobs = o.jobs;
  options.mission.simulation = simulation;
  options.mission.simulation.local_time_budget_s = o.local_budget_s;
  options.mission.simulation.decision_budget_s = o.decision_budget_s;
  options.mission.global_planner = o.global;
  options.mission.stop = interrupt_token();
  options.only_events = o.only;
  const std::optional<CampaignMix> mix = campaign_mix_named(o.mix);
  if (!mix) throw InputError("", "--mix", "must be single, hold, way-back or wide, not '" + o.mix + "'");
  options.mix = *mix;
  OwnedOutputs owned(dir, {"campaign.json", "campaign.md"});
  for (const std::size_t e : o.only) owned.own(event_file_name(e));
  const CampaignResult result =
      naming_options({{"local_replanner", "--local"}}, [&] { return run_campaign(scenario, options); });
  throw_if_interrupted();
  const std::vector<std::string> event_files =
      write_event_scenarios(o, methods, command, scenario, scenario_argument_text(o.scenario), result, dir);

  std::vector<std::vector<std::string>> table{campaign_columns};
  nlohmann::json summary = nlohmann::json::object();
  std::size_t unsafe = 0;
  for (const std::string& m : methods) {
    const Tally t = tally(result.flights, m);
    unsafe += t.unsafe;
    table.push_back(row(m, t));
    summary[m] = to_json(t);
  }
  nlohmann::json flights = nlohmann::json::array();
  for (const CampaignFlight& f : result.flights) flights.push_back(to_json(f));
  const nlohmann::json doc = {{"command", command},
                              {"scenario", scenario.name},
                              {"scenario_source", scenario.source},
                              {"events", o.events},
                              {"only_events", o.only},
                              {"seed", o.seed},
                              {"mix", std::string(to_string(result.mix))},
                              {"event_kind", result.kind == CampaignEventKind::Threat ? "threat" : "no-fly zone"},
                              {"global_planner", o.global},
                              {"reference", to_json(result.reference)},
                              {"summary", summary},
                              {"flights", flights}};
  write_file_atomically(dir / "campaign.json", doc.dump(2) + "\n");

  std::ostringstream md;
  md << "# Random pop-up campaign: " << scenario.name << "\n\nCommand: `" << command << "`\n\n";
  md << "|";
  for (const auto& c : campaign_columns) md << " " << c << " |";
  md << "\n|";
  for (std::size_t i = 0; i < campaign_columns.size(); ++i) md << (i == 0 ? " --- |" : " ---: |");
  md << "\n";
  for (std::size_t r = 1; r < table.size(); ++r) {
    md << "|";
    for (const auto& c : table[r]) md << " " << c << " |";
    md << "\n";
  }
  md << "\nNot safe:\n\n";
  for (const CampaignFlight& f : result.flights) {
    if (f.outcome == CampaignOutcome::Safe) continue;
    md << "- event " << f.event_index << " (" << f.local_replanner << "): " << to_string(f.outcome) << ", "
       << to_string(f.status) << ", " << f.first_violation << "\n";
  }
  write_file_atomically(dir / "campaign.md", md.str());
  owned.keep();

  std::vector<std::size_t> width(campaign_columns.size(), 0);
  for (const auto& r : table)
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  std::cout << "campaign  " << scenario.name << ": " << o.events << " "
            << (result.kind == CampaignEventKind::Threat ? "threats" : "no-fly zones") << " along the reference ("
            << result.reference.trajectory.size() << " waypoints), seed " << o.seed << "\n";
  for (const auto& r : table) {
    for (std::size_t i = 0; i < r.size(); ++i) std::cout << r[i] << std::string(width[i] - r[i].size() + 2, ' ');
    std::cout << '\n';
  }
  std::cout << "files: " << (dir / "campaign.json").string() << ", " << (dir / "campaign.md").string() << '\n';
  for (const std::string& line : event_files) std::cout << line << '\n';
  context.exit_code = unsafe == 0 ? 0 : 1;
}

}  // namespace

void add_campaign_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<CampaignCliOptions>();
  auto* cmd =
      app.add_subcommand("campaign",
                         "fly seeded random pop-up events along the scene's reference with each local replanner and "
                         "classify every flight safe, unavoidable or unsafe; exit 1 if any is unsafe");
  cmd->add_option("SCENARIO", options->scenario, scenario_argument_help);
  cmd->add_option("--events", options->events, "number of random events (default 200)");
  cmd->add_option("--seed", options->seed, "seed of the draw and of the flights (default 1)");
  cmd->add_option("--mix", options->mix,
                  "what each flight meets: single (one random event, default), hold (the goal closed, then an event "
                  "beside the hold), way-back (the goal closed, then an event on the way back), wide (sensed zones "
                  "wider than the sensor range, thin polygons, elongated threats)");
  cmd->add_option(
      "--local", options->local,
      "comma-separated local replanners: de, de-chord, de-lattice, de-paper (the paper's DE), de-paper+seed, +polish, "
      "+shade, +rescue, +finalists, +stall, +taut (with our additions), sparse-astar (default de,sparse-astar)");
  cmd->add_option("--global", options->global,
                  "global planner of the reference and of the fallback (default improved-sparse-astar)");
  cmd->add_option("--out", options->out, "output directory for campaign.json and campaign.md (default campaign)");
  cmd->add_option("--jobs", options->jobs, "flights run in parallel (default 1; results do not depend on it)");
  cmd->add_option("--local-budget", options->local_budget_s,
                  "wall-clock cap of one local replanning call, seconds (default 10; counts bound its work "
                  "far below it, so results do not depend on the load)");
  cmd->add_option("--decision-budget", options->decision_budget_s,
                  "wall-clock cap of one whole decision (every local call and the global fallback), seconds; "
                  "when spent the contingency answers (default 0: none)");
  add_decision_time_options(*cmd, options->decision_time);
  cmd->add_option("--only", options->only,
                  "fly only these events (comma-separated indices of the events drawn, as in campaign.json), "
                  "each as in the whole campaign, and write DIR/event-N.yaml: the scenario with that event "
                  "alone and the flight's seed, for `uavplan run`")
      ->delimiter(',');
  cmd->callback([options, &context] {
    std::string command = "uavplan campaign";
    if (!options->scenario.empty()) command += " " + options->scenario;
    command += " --events " + std::to_string(options->events) + " --seed " + std::to_string(options->seed) +
               " --local " + options->local;
    if (options->global != CampaignCliOptions{}.global) command += " --global " + options->global;
    if (options->local_budget_s != CampaignCliOptions{}.local_budget_s) {
      command += " --local-budget " + round_trip_number(options->local_budget_s);
    }
    if (options->decision_budget_s != CampaignCliOptions{}.decision_budget_s) {
      command += " --decision-budget " + round_trip_number(options->decision_budget_s);
    }
    command += decision_time_arguments(options->decision_time);
    if (!options->only.empty()) {
      std::string list;
      for (const std::size_t e : options->only) list += (list.empty() ? "" : ",") + std::to_string(e);
      command += " --only " + list;
    }
    run(*options, command, context);
  });
}

}  // namespace uavplan::cli
