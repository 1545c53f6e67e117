#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/scenario/pop_up_event.hpp"

namespace uavplan {

/// Decides when each pop-up event becomes known to the vehicle (SPEC §8): it exists from
/// appear_time_s on; a Sensor event is detected once the vehicle is within sensor_range_m
/// horizontally of the nearest part of its reach (PopUpEvent::reach_distance_m: a zone's
/// footprint, a threat's region of influence_probability), a Broadcast event at its
/// appear time wherever the vehicle is. Each event is reported once.
class EventMonitor {
 public:
  EventMonitor(std::span<const PopUpEvent> events, double sensor_range_m, PopUpEvent::ThreatReach reach,
               double horizontal_unit_m);

  /// Indices (into the events given) newly known at this time and position, in order.
  /// threat_height_m, when given, replaces the reach's height from this poll on (distance_m
  /// too): the lowest a threat's field can reach and still matter to the vehicle now (it
  /// could come within h_min of where it flies).
  std::vector<std::size_t> poll(double time_s, const Vec3& position, std::optional<double> threat_height_m = {});
  /// Horizontal distance from the position to the nearest part of the event's reach, metres.
  double distance_m(std::size_t index, const Vec3& position) const;
  bool known(std::size_t index) const { return known_[index]; }
  std::size_t pending() const noexcept;

 private:
  std::span<const PopUpEvent> events_;
  double sensor_range_m_;
  PopUpEvent::ThreatReach reach_;
  double unit_m_;
  std::vector<bool> known_;
};

}  // namespace uavplan
