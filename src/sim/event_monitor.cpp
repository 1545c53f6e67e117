#include "uavplan/sim/event_monitor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace uavplan {

EventMonitor::EventMonitor(std::span<const PopUpEvent> events, double sensor_range_m, PopUpEvent::ThreatReach reach,
                           double horizontal_unit_m)
    : events_(events),
      sensor_range_m_(sensor_range_m),
      reach_(reach),
      unit_m_(horizontal_unit_m),
      known_(events.size(), false) {
  for (const PopUpEvent& e : events_) {
    if (e.threat.has_value() == e.no_fly_zone.has_value()) {
      throw std::invalid_argument("pop-up event '" + e.name + "' must hold exactly one of a threat and a no-fly zone");
    }
  }
}

double EventMonitor::distance_m(std::size_t index, const Vec3& position) const {
  return events_[index].reach_distance_m(horizontal(position), reach_, unit_m_);
}

std::vector<std::size_t> EventMonitor::poll(double time_s, const Vec3& position,
                                            std::optional<double> threat_height_m) {
  if (threat_height_m) reach_.height_m = *threat_height_m;
  std::vector<std::size_t> found;
  for (std::size_t i = 0; i < events_.size(); ++i) {
    if (known_[i] || time_s < events_[i].appear_time_s) continue;
    const bool seen =
        events_[i].detection == PopUpEvent::Detection::Broadcast || distance_m(i, position) <= sensor_range_m_;
    if (!seen) continue;
    known_[i] = true;
    found.push_back(i);
  }
  return found;
}

std::size_t EventMonitor::pending() const noexcept {
  return static_cast<std::size_t>(std::count(known_.begin(), known_.end(), false));
}

}  // namespace uavplan
