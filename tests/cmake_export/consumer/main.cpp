// Built against an installed uavplan: checks that headers, library and dependencies are
// all found through the package config, and that the library answers a real query.
#include <cstdio>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/vehicle/trajectory_validator.hpp"

int main() {
  uavplan::MapSpec spec;
  spec.bounds = {0, 1000, 0, 1000};
  spec.resolution_m = 50;
  spec.peaks = {{"hill", 500, 500, 300, 200, 200}};
  const uavplan::EquivalentDigitalMap map(spec);
  const uavplan::VehicleLimits limits;
  const uavplan::TrajectoryValidator validator(map, limits);
  const bool over_hill_low = validator.point_ok({500, 500, 320});
  const bool over_hill_high = validator.point_ok({500, 500, 400});
  if (over_hill_low || !over_hill_high) {
    std::puts("consumer: unexpected validator answer");
    return 1;
  }
  std::puts("consumer: find_package(uavplan) works");
  return 0;
}
