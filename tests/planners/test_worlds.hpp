#pragma once
// Small hand-built worlds for the planner tests, each with one obstacle kind so that a
// test can tell which rule blocked the direct route.
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "../support/circle_zone.hpp"
#include "uavplan/cost/cost_model.hpp"
#include "uavplan/facade/mission.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/planners/global_planner.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan::test {

/// A map spec and vehicle as a Mission (the facade owns what a PlanningProblem borrows),
/// with the names the planner tests use for its parts.
struct World {
  Mission mission;
  std::shared_ptr<const EquivalentDigitalMap> map;
  VehicleLimits vehicle;
  const TrajectoryValidator* validator;
  const CostModel* cost;

  World(MapSpec spec, VehicleLimits limits, CostWeights weights = {})
      : mission(scenario_of(std::move(spec), limits, weights)),
        map(mission.shared_map()),
        vehicle(limits),
        validator(&mission.validator()),
        cost(&mission.cost_model()) {}

  PlanningProblem problem(const Vec3& start, const Vec3& goal, std::optional<double> range_m = std::nullopt) const {
    PlanningProblem p = mission.problem(start, goal);
    if (range_m) p.max_range_m = *range_m;
    return p;
  }

 private:
  static Scenario scenario_of(MapSpec spec, const VehicleLimits& limits, const CostWeights& weights) {
    Scenario s;
    s.name = "test world";
    s.map = std::move(spec);
    s.vehicle = limits;
    s.cost = weights;
    return s;
  }
};

/// Flat ground at 0 m over [0, w] x [0, d] metres, 100 m grid.
inline MapSpec flat_spec(double width_m, double depth_m) {
  MapSpec spec;
  spec.bounds = {0.0, width_m, 0.0, depth_m};
  spec.resolution_m = 100.0;
  return spec;
}

/// A Gaussian ridge of peaks along x = x_m from y0 to y1 (metres), tall enough to block.
inline void add_wall(MapSpec& spec, double x_m, double y0_m, double y1_m, double height_m) {
  for (double y = y0_m; y <= y1_m + 1e-9; y += 250.0) {
    spec.peaks.push_back(Peak{"wall", x_m, y, height_m, 300.0, 300.0});
  }
}

using test_support::circle_zone;

/// SPEC §9's mountain scene in C++ (the same numbers as scenarios/paper-mountain.yaml,
/// without its threats); the grid A* tests use it.
inline MapSpec paper_mountain_spec() {
  MapSpec spec;
  spec.bounds = {0.0, 50'000.0, 0.0, 30'000.0};
  spec.resolution_m = 100.0;
  spec.horizontal_unit_m = 1000.0;
  spec.base_terrain = BaseTerrain{1.0, 0.3, 0.6, 0.2, 0.4, 0.5, 0.35, 120.0, 2.5};
  const double peaks[7][5] = {{10, 8, 1900, 4, 4},  {18, 16, 2300, 5, 3.5}, {26, 9, 2100, 4.5, 5},
                              {28, 22, 1800, 4, 4}, {15, 25, 1600, 5, 4},   {36, 13, 1700, 3.5, 4.5},
                              {22, 4, 1500, 4, 3}};
  for (const auto& p : peaks) {
    spec.peaks.push_back(Peak{"peak", p[0] * 1000, p[1] * 1000, p[2], p[3] * 1000, p[4] * 1000});
  }
  return spec;
}

inline VehicleLimits paper_vehicle() {
  VehicleLimits v;
  v.ceiling = Ceiling{Ceiling::Reference::AboveDatum, 1000.0};
  return v;
}

inline const Vec3 paper_mountain_start{2000.0, 2000.0, 600.0};
inline const Vec3 paper_mountain_goal{35000.0, 20000.0, 900.0};

}  // namespace uavplan::test
