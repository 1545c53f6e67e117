#include "uavplan/plot/mission_figures.hpp"

#include <algorithm>
#include <cstdio>

namespace uavplan::plot {

MissionFigureInput mission_figure_input(const Scenario& scenario, const MissionRun& run, const std::string& title) {
  MissionFigureInput in;
  RunPlotData& d = in.data;
  d.title = title;
  d.start = scenario.start;
  d.goal = scenario.goal;
  d.min_clearance_m = scenario.vehicle.min_clearance_m;
  d.ceiling = scenario.vehicle.ceiling;
  d.reference = run.global.trajectory;
  char line[256];
  if (run.flight && run.flight->final_map) {
    const SimulationResult& f = *run.flight;
    in.map = f.final_map;
    d.flown = f.flown;
    d.waypoints = f.final_waypoints;
    for (const auto& r : f.replans) d.replan_positions.push_back(r.position);
    for (const auto& e : f.detections) d.pop_up_names.push_back(e.name);
    for (const PopUpEvent& e : scenario.events) {
      // Detections carry the event's name; the fused threat or zone may have its own.
      if (std::find(d.pop_up_names.begin(), d.pop_up_names.end(), e.name) == d.pop_up_names.end()) continue;
      if (e.threat) d.pop_up_names.push_back(e.threat->name);
      if (e.no_fly_zone) d.pop_up_names.push_back(e.no_fly_zone->name);
    }
    double latency = 0.0;
    for (const auto& r : f.replans) latency = std::max(latency, r.latency_s);
    std::snprintf(line, sizeof line, "flown %.1f km, J %.0f, %zu replanning(s), worst latency %.0f ms, %s",
                  f.flown_length_m / 1000.0, f.flown_cost.total, f.replans.size(), 1000.0 * latency,
                  run.success() ? "feasible" : "NOT feasible / goal not reached");
  } else {
    in.map = std::make_shared<const EquivalentDigitalMap>(scenario.map);
    d.reference_label = "planned trajectory";
    std::snprintf(line, sizeof line, "not flown: %s", run.global.reason.c_str());
  }
  in.summary = line;
  return in;
}

void draw_mission_comparison(const Scenario& scenario, const MissionRun& a, const std::string& label_a,
                             const MissionRun& b, const std::string& label_b, const std::filesystem::path& out,
                             FigureSize size) {
  const MissionFigureInput left = mission_figure_input(scenario, a, label_a);
  const MissionFigureInput right = mission_figure_input(scenario, b, label_b);
  draw_comparison_figure({*left.map, left.data, left.summary}, {*right.map, right.data, right.summary},
                         scenario.name + ": " + label_a + " vs " + label_b, out, size);
}

}  // namespace uavplan::plot
