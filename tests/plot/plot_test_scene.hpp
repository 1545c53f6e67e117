#pragma once
// A small scene that exercises every layer a figure draws: a hill, a static and a pop-up
// threat, a building, a no-fly zone, and red/green paths crossing it.
#include <memory>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/run_figures.hpp"

namespace uavplan::plot::test {

inline std::unique_ptr<EquivalentDigitalMap> small_map() {
  MapSpec spec;
  spec.bounds = {0.0, 6000.0, 0.0, 4000.0};
  spec.resolution_m = 100.0;
  spec.peaks.push_back({"hill", 2500.0, 2000.0, 700.0, 900.0, 900.0});
  spec.threats.push_back({"radar", 4500.0, 1000.0, 900.0, 1.0, 2.0, 2.0, 1.0});
  spec.buildings.push_back({"tower", {{1000.0, 3000.0}, {1300.0, 3000.0}, {1300.0, 3300.0}, {1000.0, 3300.0}}, 400.0});
  NoFlyZone zone;
  zone.name = "airfield";
  zone.centre = {5000.0, 3200.0};
  zone.radius_m = 500.0;
  spec.no_fly_zones.push_back(zone);
  auto map = std::make_unique<EquivalentDigitalMap>(spec);
  map->add_threat({"pop-up", 3800.0, 2600.0, 1200.0, 1.0, 3.0, 3.0, 1.0});
  return map;
}

inline RunPlotData small_run() {
  RunPlotData d;
  d.title = "Plot test scene";
  d.start = {300.0, 300.0, 300.0};
  d.goal = {5700.0, 3700.0, 500.0};
  d.reference.points = {d.start, {2000.0, 500.0, 900.0}, {4000.0, 2500.0, 1400.0}, d.goal};
  d.flown.points = {d.start, {2000.0, 500.0, 900.0}, {3000.0, 1600.0, 1000.0}, {4600.0, 2000.0, 1100.0}, d.goal};
  d.waypoints = d.flown.points;
  d.replan_positions = {{3000.0, 1600.0, 1000.0}};
  d.pop_up_names = {"pop-up"};
  d.ceiling.reference = Ceiling::Reference::AboveDatum;
  d.ceiling.value_m = 1600.0;
  return d;
}

}  // namespace uavplan::plot::test
