// `uavplan check [SCENARIO] TRAJECTORY.csv`: judges any trajectory file with the one
// validator (SPEC §4). Exit 0 when feasible, 1 when not, 2 on bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "fixed_format.hpp"
#include "interruption.hpp"
#include "scenario_argument.hpp"
#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/scenario/trajectory_check.hpp"

namespace uavplan::cli {

namespace {

/// Violations listed by default in the text and in --json; every one is counted.
constexpr std::size_t max_listed_violations = 20;
constexpr std::size_t max_json_violations = 1000;

struct CheckOptions {
  std::string first;   // SCENARIO, or TRAJECTORY when it is the only argument
  std::string second;  // TRAJECTORY
  std::string json_path;
  bool with_events = false;
  std::string model = "auto";
  std::string plan_path;
  bool all_violations = false;
};

/// The violation's amount in words, in the constraint's unit (degrees for angles).
std::string describe_amount(const Violation& v, const VehicleLimits& limits) {
  switch (v.kind) {
    case ViolationKind::NonFinite: return "a coordinate is NaN or infinite";
    case ViolationKind::TooFewPoints:
      return "only " + fixed(v.amount, 0) + " waypoint(s); a trajectory needs at least 2";
    case ViolationKind::OutOfBounds: return fixed(v.amount) + " m outside the map bounds";
    case ViolationKind::MinLegLength:
      return "segment is " + fixed(v.amount) + " m shorter than l_min (" + fixed(limits.min_leg_length_m) + " m)";
    case ViolationKind::MaxRange: return "path is " + fixed(v.amount) + " m longer than l_max";
    case ViolationKind::Clearance:
      return fixed(v.amount) +
             " m short of the required clearance above the equivalent height "
             "(h_min " +
             fixed(limits.min_clearance_m) + " m)";
    case ViolationKind::LateralClearance:
      return "an obstacle " + fixed(v.amount) + " m inside the lateral margin (" +
             fixed(limits.min_lateral_clearance_m) + " m)";
    case ViolationKind::TurnRadius: return "leg " + fixed(v.amount) + " m too short to hold the turn arcs at its ends";
    case ViolationKind::PitchRadius: return "leg " + fixed(v.amount) + " m too short to hold its pitch transitions";
    case ViolationKind::Turn:
      return "turn exceeds the " + fixed(limits.max_turn_rad * rad_to_deg) + " deg limit by " +
             fixed(v.amount * rad_to_deg, 2) + " deg";
    case ViolationKind::Climb:
      return "climb/dive angle exceeds the " + fixed(limits.max_climb_rad * rad_to_deg) + " deg limit by " +
             fixed(v.amount * rad_to_deg, 2) + " deg";
    case ViolationKind::NoFlyZone: return fixed(v.amount) + " m flown inside a no-fly zone";
    case ViolationKind::Ceiling: return fixed(v.amount) + " m above the ceiling";
    case ViolationKind::TimeOrder:
      return "time does not advance: " + fixed(v.amount, 3) + " s back from the sample before";
    case ViolationKind::Speed:
      return "speed " + fixed(v.amount, 2) + " m/s outside the vehicle's " + fixed(limits.speed_mps) +
             " m/s (10 % either way)";
    case ViolationKind::TurnRate:
      return "yaw rate " + fixed(v.amount * rad_to_deg, 2) + " deg/s over the " +
             fixed(limits.max_yaw_rate_radps * rad_to_deg) + " deg/s limit";
    case ViolationKind::PitchRate:
      return "pitch rate " + fixed(v.amount * rad_to_deg, 2) + " deg/s over the " +
             fixed(limits.max_pitch_rate_radps * rad_to_deg) + " deg/s limit";
    case ViolationKind::Tracking:
      return fixed(v.amount) + " m farther from the certified path than the tracking tolerance (" +
             fixed(limits.tracking_tolerance_m) + " m)";
  }
  return fixed(v.amount);
}

void run_check(const CheckOptions& options, CommandContext& context) {
  const bool builtin = options.second.empty();
  const std::string scenario_argument = builtin ? std::string() : options.first;
  const std::string trajectory_path = builtin ? options.first : options.second;

  install_interrupt_handlers();
  Scenario s = load_scenario_argument(scenario_argument);
  const Trajectory trajectory = read_trajectory_csv(trajectory_path);
  // The verdict file is replaced atomically; a check interrupted before its end removes it
  // (an earlier check's verdict would read as this one's). Bad input leaves it alone.
  OwnedOutputs owned({}, {});
  if (!options.json_path.empty()) owned.add(options.json_path);
  PathModel model = PathModel::Flyable;
  if (options.model == "flown") {
    model = PathModel::Polyline;
  } else if (options.model == "auto") {
    const auto& cols = trajectory.extra_columns;
    if (std::find(cols.begin(), cols.end(), "t") != cols.end()) model = PathModel::Polyline;
  } else if (options.model != "plan") {
    throw InputError("", "--model", "must be plan, flown or auto, got '" + options.model + "'");
  }
  CheckRequest request;
  request.model = model;
  request.with_events = options.with_events;
  // A flown track's times, when it has them, are checked against the vehicle's dynamics
  // (speed, time order, yaw and pitch rates), and against the plan it followed when one is
  // given.
  if (model == PathModel::Polyline) {
    const auto& cols = trajectory.extra_columns;
    const auto t = std::find(cols.begin(), cols.end(), "t");
    if (t != cols.end()) {
      request.times_s.resize(trajectory.size());
      for (std::size_t i = 0; i < trajectory.size(); ++i) {
        request.times_s[i] = trajectory.extra(i, std::size_t(t - cols.begin()));
      }
    }
    if (!options.plan_path.empty()) request.followed_plan = read_trajectory_csv(options.plan_path).points;
  } else if (!options.plan_path.empty()) {
    throw InputError(options.plan_path, "--plan",
                     "a plan is compared with a flown track (--model flown, or a 't' column)");
  }
  // Judged with the margin of the model asked for, not the planning one: the loader's map
  // is let go first so that two large maps are never held at once.
  s.checked_map.reset();
  const std::shared_ptr<const EquivalentDigitalMap> map = judging_map(s, request);
  const CheckResult checked = check_trajectory(s, *map, trajectory.points, request);
  const ValidationReport& report = checked.verdict;
  const CostBreakdown& cost = checked.cost;
  const double l_max = checked.max_range_m;
  // The judging is done in one go (seconds for a long track); the signal is looked at after.
  throw_if_interrupted();

  std::ostream& out = std::cout;
  out << "scenario:      " << s.name << " (" << s.source << ")"
      << (options.with_events ? ", with every pop-up event fused in" : "") << '\n';
  out << "trajectory:    " << trajectory_path << " (" << trajectory.size()
      << (model == PathModel::Flyable ? " waypoints, certified as the flyable path along them with the "
                                        "tracking tolerance)\n"
                                      : " samples of a flown track, judged with the bare limits)\n");
  out << "length:        " << fixed(report.length_m) << " m (l_max " << fixed(l_max) << " m)\n";
  if (std::isfinite(report.min_clearance_m)) {
    out << "min clearance: " << fixed(report.min_clearance_m) << " m (h_min " << fixed(s.vehicle.min_clearance_m)
        << " m, lateral margin " << fixed(map->lateral_margin_m()) << " m)\n";
  }
  out << "cost:          J " << fixed(cost.total) << " (length " << fixed(cost.length_m) << " m, exposure "
      << fixed(cost.exposure_m) << " m)\n";
  out << "verdict:       " << (report.feasible() ? "FEASIBLE" : "INFEASIBLE");
  if (!report.feasible()) {
    out << " (" << report.violations.size() << (report.violations.size() == 1 ? " violation)" : " violations)");
  }
  out << '\n';
  // A track that breaks a limit everywhere is summarised, not listed in full (issue 30).
  const std::size_t listed =
      options.all_violations ? report.violations.size() : std::min(report.violations.size(), max_listed_violations);
  for (std::size_t k = 0; k < listed; ++k) {
    const Violation& v = report.violations[k];
    out << "  " << k + 1 << ". " << to_string(v.kind) << ", "
        << (v.kind == ViolationKind::Turn ? "at waypoint " : "segment ") << v.segment << ", at (" << fixed(v.where.x())
        << ", " << fixed(v.where.y()) << ", " << fixed(v.where.z()) << ") m: " << describe_amount(v, s.vehicle) << '\n';
  }
  if (listed < report.violations.size()) {
    std::map<std::string, std::size_t> more;
    for (std::size_t k = listed; k < report.violations.size(); ++k)
      ++more[std::string(to_string(report.violations[k].kind))];
    out << "  ... and " << report.violations.size() - listed << " more (";
    for (auto it = more.begin(); it != more.end(); ++it) {
      out << (it == more.begin() ? "" : ", ") << it->second << " " << it->first;
    }
    out << "); --all-violations lists every one\n";
  }

  if (!options.json_path.empty()) {
    const nlohmann::json doc = {
        {"scenario", s.name},
        {"scenario_source", s.source},
        {"trajectory", trajectory_path},
        {"waypoints", trajectory.size()},
        {"with_events", options.with_events},
        {"model", model == PathModel::Flyable ? "plan" : "flown"},
        {"verdict", to_json(report, options.all_violations ? report.violations.size() : max_json_violations)},
        {"cost", to_json(cost)}};
    write_file_atomically(options.json_path, doc.dump(2) + "\n");
  }
  owned.keep();
  context.exit_code = report.feasible() ? 0 : 1;
}

}  // namespace

void add_check_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<CheckOptions>();
  auto* cmd =
      app.add_subcommand("check",
                         "check a trajectory CSV (x,y,z,... metres, local frame) against every constraint of the "
                         "scenario; exit 0 if feasible, 1 if not, 2 on bad input");
  cmd->add_option("SCENARIO", options->first,
                  std::string(scenario_argument_help) +
                      "; with a single argument, that argument is the trajectory and the "
                      "built-in scene is used")
      ->required();
  cmd->add_option("TRAJECTORY", options->second, "trajectory CSV file");
  cmd->add_option("--json", options->json_path, "also write the verdict as JSON to this file");
  cmd->add_flag("--all-violations", options->all_violations,
                "list every violation, in the text and in --json (by default the first 20 and 1000, the rest "
                "counted by kind)");
  cmd->add_option("--plan", options->plan_path,
                  "with a flown track: the waypoints it followed (CSV); samples farther from their certified "
                  "path than the tracking tolerance are violations");
  cmd->add_option("--model", options->model,
                  "plan: waypoints, certified as the flyable path along them (fillets, pitch "
                  "transitions, tracking tolerance); flown: samples of a flown track, judged as a "
                  "polyline with the bare limits; auto (default): flown when the CSV has a 't' column");
  cmd->add_flag("--with-events", options->with_events,
                "judge against the map with every pop-up threat and no-fly zone fused in");
  cmd->callback([options, &context] { run_check(*options, context); });
}

}  // namespace uavplan::cli
