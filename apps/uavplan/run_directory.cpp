#include "run_directory.hpp"

#include <fstream>
#include <sstream>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/exported_mission.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/reports/report_json.hpp"
#include "uavplan/reports/simulation_json.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::cli {

std::string scenario_argument_text(const std::string& argument) {
  if (argument.empty() || argument == "-") return std::string(builtin_paper_mountain_yaml());
  std::filesystem::path path(argument);
  if (std::filesystem::is_directory(path)) path /= "scenario.yaml";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void own_scenario_copy(OwnedOutputs& owned, const std::filesystem::path& dir, const std::string& scenario_argument) {
  const std::filesystem::path copy = dir / "scenario.yaml";
  if (!scenario_argument.empty() && scenario_argument != "-") {
    std::filesystem::path input(scenario_argument);
    if (std::filesystem::is_directory(input)) input /= "scenario.yaml";
    std::error_code ec;
    if (std::filesystem::equivalent(input, copy, ec)) return;
  }
  owned.own("scenario.yaml");
}

namespace {

Trajectory waypoints(const std::vector<Vec3>& points) {
  Trajectory t;
  t.points = points;
  return t;
}

}  // namespace

void write_run_directory(const std::filesystem::path& dir, const std::string& scenario_text, const Scenario& scenario,
                         const MissionRun& run) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "--out", "cannot create the run directory: " + ec.message());
  }
  write_file_atomically(dir / "scenario.yaml", relocatable_scenario_text(scenario_text, scenario));
  write_trajectory_csv(dir / "reference.csv", run.global.trajectory);

  nlohmann::json metrics = {{"command", "run"},
                            {"scenario", scenario.name},
                            {"scenario_source", scenario.source},
                            {"global_planner", run.global_planner},
                            {"local_replanner", run.local_replanner},
                            {"seed", run.seed},
                            {"success", run.success()},
                            {"global", to_json(run.global)}};
  nlohmann::json events = {{"detections", nlohmann::json::array()}, {"replans", nlohmann::json::array()}};
  if (run.flight) {
    const SimulationResult& f = *run.flight;
    write_trajectory_csv(dir / "waypoints.csv", waypoints(f.final_waypoints));
    // The certified flyable path of the final waypoints, densified (what a consumer that
    // needs a line rather than waypoints should draw or fly).
    write_trajectory_csv(
        dir / "path.csv",
        waypoints(make_flyable_path(f.final_waypoints, scenario.vehicle.turn_radii()).densify(flyable_step_m)));
    write_trajectory_csv(dir / "trajectory.csv", f.flown);
    metrics["flight"] = simulation_summary_json(f);
    events = simulation_events_json(f);
  } else {
    // Nothing was flown: the files exist (so tools find them) and say so by being empty.
    write_trajectory_csv(dir / "waypoints.csv", run.global.trajectory);
    write_trajectory_csv(dir / "path.csv", waypoints(run.global.path.densify(flyable_step_m)));
    write_trajectory_csv(dir / "trajectory.csv", Trajectory{});
    metrics["flight"] = nullptr;
  }
  write_file_atomically(dir / "events.json", events.dump(2) + "\n");
  write_file_atomically(dir / "metrics.json", metrics.dump(2) + "\n");
}

}  // namespace uavplan::cli
