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

  /// What a threat reaches: where its probability is at least `probability`, and where
  /// its field (eq. 10) is at least `height_m`.
  struct ThreatReach {
    double probability = 0.1;
    double height_m = 0.5;
  };
  /// Horizontal distance from p to the nearest part of what the event reaches (0 inside
  /// it): a zone's footprint, or a threat's region of `reach` (an ellipse: both are level
  /// sets of eq. 10's denominator). The sensor-range test measures this, not the distance
  /// to the centre: a zone larger than the range, or long and thin, is seen by its near
  /// edge, and so is an elongated threat.
  double reach_distance_m(const Vec2& p, const ThreatReach& reach, double horizontal_unit_m) const;

  /// The event's centre (a threat's, a circle's, a polygon's vertex mean), for reports.
  Vec2 anchor() const {
    if (threat) return {threat->x_m, threat->y_m};
    if (no_fly_zone->shape == NoFlyZone::Shape::Circle) return no_fly_zone->centre;
    Vec2 sum = Vec2::Zero();
    for (const auto& v : no_fly_zone->polygon) sum += v;
    return no_fly_zone->polygon.empty() ? sum : Vec2(sum / double(no_fly_zone->polygon.size()));
  }
};

}  // namespace uavplan
