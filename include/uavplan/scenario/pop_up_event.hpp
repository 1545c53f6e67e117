#pragma once
#include <optional>
#include <string>

#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/threat.hpp"

namespace uavplan {

/// Something unknown at planning time that appears in flight (SPEC §8). It exists from
/// appear_time_s on; the vehicle learns of it either when it comes within sensor range
/// (Detection::Sensor) or at once when it appears (Detection::Broadcast, e.g. a no-fly
/// zone declared by air traffic control).
struct PopUpEvent {
  enum class Detection { Sensor, Broadcast };

  std::string name;
  double appear_time_s = 0.0;
  Detection detection = Detection::Sensor;
  /// Exactly one of these is set.
  std::optional<Threat> threat;
  std::optional<NoFlyZone> no_fly_zone;

  /// Horizontal reference point used for the sensor-range test.
  Vec2 anchor() const {
    if (threat) return {threat->x_m, threat->y_m};
    if (no_fly_zone->shape == NoFlyZone::Shape::Circle) return no_fly_zone->centre;
    Vec2 sum = Vec2::Zero();
    for (const auto& v : no_fly_zone->polygon) sum += v;
    return no_fly_zone->polygon.empty() ? sum : Vec2(sum / double(no_fly_zone->polygon.size()));
  }
};

}  // namespace uavplan
