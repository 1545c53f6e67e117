#include "uavplan/plot/run_directory_plot.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::plot {

namespace {

std::optional<Vec3> as_position(const nlohmann::json& j) {
  if (j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number()) {
    return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  }
  return std::nullopt;
}

/// What events.json (docs/simulation.md) tells the figures: the names of the events the
/// vehicle detected and where each replanning started.
struct EventSummary {
  std::vector<Vec3> replan_positions;
  std::set<std::string> detected;
};

std::optional<EventSummary> read_events(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
  EventSummary summary;
  if (!j.is_object()) throw InputError(path.string(), "", "expected a JSON object");
  for (const char* key : {"detections", "replans"}) {
    if (j.contains(key) && !j[key].is_array()) { throw InputError(path.string(), key, "expected an array"); }
  }
  for (const auto& d : j.value("detections", nlohmann::json::array())) {
    if (d.is_object() && d.contains("name") && d["name"].is_string()) {
      summary.detected.insert(d["name"].get<std::string>());
    }
  }
  for (const auto& r : j.value("replans", nlohmann::json::array())) {
    if (!r.is_object() || !r.contains("position")) continue;
    const auto position = as_position(r["position"]);
    if (!position) throw InputError(path.string(), "replans[].position", "expected [x, y, z]");
    summary.replan_positions.push_back(*position);
  }
  return summary;
}

/// "<scenario> - <methods>" from metrics.json when it names them (run: global_planner and
/// local_replanner; plan: planner.name); a missing or unreadable file only loses the suffix.
std::string methods_from_metrics(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return {};
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) return {};
  auto text = [&](const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : std::string(); };
  const std::string global = text(j.value("global_planner", nlohmann::json()));
  const std::string local = text(j.value("local_replanner", nlohmann::json()));
  if (!global.empty()) return local.empty() ? global : global + " + " + local;
  if (j.contains("planner") && j["planner"].is_object()) return text(j["planner"].value("name", nlohmann::json()));
  return {};
}

/// A run whose global plan failed writes header-only CSVs: an empty path, not an error.
Trajectory read_maybe_empty(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  int rows = 0;
  while (rows < 2 && std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++rows;
  }
  if (rows < 2) return {};
  return read_trajectory_csv(path);
}

std::vector<Vec3> points_or_empty(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return {};
  return read_maybe_empty(path).points;
}

}  // namespace

RunDirectoryContents load_run_directory(const std::filesystem::path& dir) {
  const auto scenario_path = dir / "scenario.yaml";
  if (!std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), "", "not a directory (expected a run or plan output directory)");
  }
  if (!std::filesystem::exists(scenario_path)) {
    throw InputError(scenario_path.string(), "", "missing: a run directory holds a copy of its scenario");
  }
  const Scenario scenario = load_scenario_file(scenario_path);
  RunDirectoryContents out;
  // The figures read only the ground and the fused grid, which the loader's map already
  // holds: sharing them saves the command a second build of the map (issue 34, one map per
  // command); only its floor, which no figure reads, is dilated again.
  out.map = scenario.checked_map ? std::make_unique<EquivalentDigitalMap>(scenario.checked_map->with_lateral_margin(
                                       scenario.checked_map->lateral_margin_m()))
                                 : std::make_unique<EquivalentDigitalMap>(scenario.map);
  const std::optional<EventSummary> events = read_events(dir / "events.json");
  RunPlotData& data = out.data;
  for (const PopUpEvent& e : scenario.events) {
    // A run's figure shows the map the flight ended with: only the events it detected.
    // Without events.json (a plan directory) every event is drawn, so the figure shows
    // what the plan will meet.
    if (events && !events->detected.contains(e.name)) continue;
    if (e.threat) {
      out.map->add_threat(*e.threat);
      data.pop_up_names.push_back(e.threat->name);
    }
    if (e.no_fly_zone) {
      out.map->add_no_fly_zone(*e.no_fly_zone);
      data.pop_up_names.push_back(e.no_fly_zone->name);
    }
    data.pop_up_names.push_back(e.name);
  }
  data.title = scenario.name.empty() ? dir.filename().string() : scenario.name;
  if (const std::string methods = methods_from_metrics(dir / "metrics.json"); !methods.empty()) {
    data.title += " - " + methods;
  }
  data.start = scenario.start;
  data.goal = scenario.goal;
  data.min_clearance_m = scenario.vehicle.min_clearance_m;
  data.ceiling = scenario.vehicle.ceiling;
  if (events) data.replan_positions = events->replan_positions;
  const auto reference = dir / "reference.csv";
  const auto trajectory = dir / "trajectory.csv";
  if (!std::filesystem::exists(trajectory)) { throw InputError(trajectory.string(), "", "missing: nothing to draw"); }
  if (std::filesystem::exists(reference)) {
    data.reference = read_maybe_empty(reference);
    data.flown = read_maybe_empty(trajectory);
    data.waypoints = points_or_empty(dir / "waypoints.csv");
  } else {
    // A plan directory: its one trajectory is the planned reference.
    data.reference = read_maybe_empty(trajectory);
    data.reference_label = "planned trajectory";
  }
  return out;
}

std::vector<std::filesystem::path> plot_run_directory(const std::filesystem::path& directory,
                                                      std::span<const FigureFormat> formats, FigureSize size) {
  const RunDirectoryContents contents = load_run_directory(directory);
  return draw_run_figures(*contents.map, contents.data, directory / "figures", formats, size);
}

}  // namespace uavplan::plot
