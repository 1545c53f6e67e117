#pragma once
// A circular no-fly zone from the ground to infinity, as most tests declare one.
#include <string>
#include <utility>

#include "uavplan/map/no_fly_zone.hpp"

namespace uavplan::test_support {

inline NoFlyZone circle_zone(std::string name, double x_m, double y_m, double radius_m) {
  NoFlyZone z;
  z.name = std::move(name);
  z.shape = NoFlyZone::Shape::Circle;
  z.centre = Vec2(x_m, y_m);
  z.radius_m = radius_m;
  return z;
}

}  // namespace uavplan::test_support
