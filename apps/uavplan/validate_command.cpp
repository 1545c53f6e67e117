// `uavplan validate [SCENARIO]`: loads a scenario (every consistency check of the loader
// runs), builds its map and prints a summary, so a user sees what the planners will see.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "command.hpp"
#include "fixed_format.hpp"
#include "scenario_argument.hpp"
#include "uavplan/scenario/planning_map.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/map/map_memory_budget.hpp"
#include "uavplan/sim/flight_simulator.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

namespace uavplan::cli {

namespace {

std::string point(const Vec3& p) { return "(" + fixed(p.x()) + ", " + fixed(p.y()) + ", " + fixed(p.z()) + ") m"; }

std::string ceiling_text(const Ceiling& c) {
  switch (c.reference) {
    case Ceiling::Reference::None: return "none";
    case Ceiling::Reference::AboveDatum: return fixed(c.value_m) + " m above the datum";
    case Ceiling::Reference::AboveGround: return fixed(c.value_m) + " m above ground";
  }
  return "none";
}

void print_endpoint(std::ostream& out, const char* label, const Vec3& p, const EquivalentDigitalMap& map) {
  const double ground = map.ground_height_m(p.x(), p.y());
  const double low_ground = map.low_ground_height_m(p.x(), p.y());
  const double obstacle = map.obstacle_height_m(p.x(), p.y());
  out << label << point(p) << ", " << fixed(p.z() - ground) << " m above ground";
  // Where the envelopes differ (a raster coarser than its cells' relief), the height an
  // above-ground ceiling is measured by.
  if (fixed(p.z() - low_ground) != fixed(p.z() - ground)) {
    out << " (" << fixed(p.z() - low_ground) << " m above the low ground)";
  }
  out << ", clearance " << fixed(p.z() - obstacle) << " m above the equivalent height\n";
}

void print_events(std::ostream& out, const Scenario& s) {
  out << "events:            " << s.events.size() << '\n';
  for (const PopUpEvent& e : s.events) {
    const Vec2 anchor = e.anchor();
    const SimulationOptions defaults;
    // As the flight senses it (FlightSimulator::run), from the lower of the start and goal.
    const PopUpEvent::ThreatReach reach{
        defaults.threat_influence_probability,
        std::max(0.5, std::min(s.start.z(), s.goal.z()) - s.vehicle.min_clearance_m - s.vehicle.tracking_tolerance_m)};
    const double from_start = e.reach_distance_m(horizontal(s.start), reach, s.map.horizontal_unit_m);
    out << "  - " << e.name << ": " << (e.threat ? "threat" : "no-fly zone") << " at (" << fixed(anchor.x()) << ", "
        << fixed(anchor.y()) << ") m, appears at " << fixed(e.appear_time_s) << " s, ";
    if (e.detection == PopUpEvent::Detection::Broadcast) {
      out << "broadcast (known as soon as it appears)";
    } else {
      out << "detected by the sensor (range " << fixed(s.vehicle.sensor_range_m) << " m)";
    }
    out << ", its reach " << fixed(from_start / 1000.0, 2) << " km from the start";
    if (e.detection == PopUpEvent::Detection::Sensor && from_start <= s.vehicle.sensor_range_m) {
      out << " (already within sensor range at the start)";
    }
    out << '\n';
  }
}

void run_validate(const std::string& argument) {
  const Scenario s = load_scenario_argument(argument);
  // It reads every node below: a map built where read would be built whole.
  require_whole_map_within_budget(s.map, "uavplan validate", s.source);
  const auto shared_map = shared_planning_map(s);
  const EquivalentDigitalMap& map = *shared_map;
  const TrajectoryValidator validator(map, s.vehicle);
  std::ostream& out = std::cout;

  const MapBounds& b = s.map.bounds;
  const HeightGrid& ground = map.ground_grid();
  const HeightGrid& low_ground = map.low_ground_grid();
  const HeightGrid& fused = map.fused_grid_everywhere();
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  double equivalent = -lowest;
  double low_lowest = lowest, low_highest = -lowest, widest = 0.0;
  for (std::size_t j = 0; j < ground.rows(); ++j) {
    for (std::size_t i = 0; i < ground.columns(); ++i) {
      lowest = std::min(lowest, ground.at(i, j));
      highest = std::max(highest, ground.at(i, j));
      equivalent = std::max(equivalent, fused.at(i, j));
      low_lowest = std::min(low_lowest, low_ground.at(i, j));
      low_highest = std::max(low_highest, low_ground.at(i, j));
      widest = std::max(widest, ground.at(i, j) - low_ground.at(i, j));
    }
  }
  for (const Building& bd : s.map.buildings) equivalent = std::max(equivalent, bd.height_m);

  out << "scenario:          " << s.name << " (" << s.source << ")\n";
  if (!s.description.empty()) out << "description:       " << s.description << '\n';
  out << "bounds:            x [" << fixed(b.x_min_m) << ", " << fixed(b.x_max_m) << "] m, y [" << fixed(b.y_min_m)
      << ", " << fixed(b.y_max_m) << "] m (" << fixed(b.width_m() / 1000.0, 2) << " km x "
      << fixed(b.depth_m() / 1000.0, 2) << " km)\n";
  out << "resolution:        " << fixed(s.map.resolution_m) << " m, grid " << ground.columns() << " x " << ground.rows()
      << " = " << ground.columns() * ground.rows() << " nodes; formula unit " << fixed(s.map.horizontal_unit_m)
      << " m\n";
  out << "terrain:           ground " << fixed(lowest) << " to " << fixed(highest)
      << " m; highest equivalent height (eq. 12, with threats and buildings) " << fixed(equivalent) << " m\n";
  if (&low_ground != &ground) {
    out << "low ground:        " << fixed(low_lowest) << " to " << fixed(low_highest) << " m, up to " << fixed(widest)
        << " m below the ground at a node (ceilings above ground are measured "
           "from it)\n";
  }
  if (s.map.elevation) {
    out << "elevation:         " << s.map.elevation->description() << ", heights above mean sea level"
        << (s.origin && s.origin->altitude_m != 0.0 ? " less the origin's altitude" : "") << '\n';
  }
  out << "layers:            base terrain " << (s.map.base_terrain ? "yes" : "no") << ", " << s.map.peaks.size()
      << " peaks, " << s.map.threats.size() << " threats, " << s.map.buildings.size() << " buildings, "
      << s.map.no_fly_zones.size() << " no-fly zones\n";
  const VehicleLimits& v = s.vehicle;
  out << "vehicle:           speed " << fixed(v.speed_mps) << " m/s, l_min " << fixed(v.min_leg_length_m)
      << " m, h_min " << fixed(v.min_clearance_m) << " m, max turn " << fixed(v.max_turn_rad * rad_to_deg)
      << " deg, max climb " << fixed(v.max_climb_rad * rad_to_deg) << " deg, ceiling " << ceiling_text(v.ceiling)
      << ", sensor range " << fixed(v.sensor_range_m) << " m\n";
  out << "cost weights:      w_length " << s.cost.length << ", w_exposure " << s.cost.exposure << '\n';
  print_endpoint(out, "start:             ", s.start, map);
  print_endpoint(out, "goal:              ", s.goal, map);
  const double distance = (s.goal - s.start).norm();
  const double l_max = v.resolved_max_range_m(s.start, s.goal);
  out << "straight line:     " << fixed(distance) << " m; l_max " << fixed(l_max) << " m ("
      << (v.max_range_m ? std::string("absolute") : fixed(v.max_range_factor, 2) + " x straight line") << ")\n";
  const std::vector<Vec3> line{s.start, s.goal};
  const ValidationReport direct = validator.validate(line, l_max);
  out << "direct flight:     " << (direct.feasible() ? "feasible" : "infeasible");
  if (!direct.feasible()) {
    std::map<std::string_view, int> kinds;
    for (const Violation& x : direct.violations) ++kinds[to_string(x.kind)];
    out << " (";
    bool first = true;
    for (const auto& [kind, count] : kinds) {
      out << (first ? "" : ", ") << count << " x " << kind;
      first = false;
    }
    out << ")";
  }
  out << '\n';
  if (s.origin) {
    out << "geo origin:        latitude " << fixed(s.origin->latitude_deg, 6) << " deg, longitude "
        << fixed(s.origin->longitude_deg, 6) << " deg, altitude " << fixed(s.origin->altitude_m) << " m\n";
  } else {
    out << "geo origin:        none (exporters use their documented default)\n";
  }
  out << "seed:              " << s.seed << '\n';
  print_events(out, s);
  for (const std::string& note : s.notes) out << "note:              " << note << '\n';
  out << "scenario OK\n";
}

}  // namespace

void add_validate_command(CLI::App& app, CommandContext& context) {
  auto argument = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("validate", "load and check a scenario, build its map and print a summary");
  cmd->add_option("SCENARIO", *argument, scenario_argument_help);
  cmd->callback([argument, &context] {
    run_validate(*argument);
    context.exit_code = 0;
  });
}

}  // namespace uavplan::cli
