#include "uavplan/formats/exported_mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "uavplan/core/input_error.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

ExportedMission make_mission(const Scenario& scenario, const Trajectory& waypoints) {
  if (waypoints.empty()) throw InputError(scenario.source, "waypoints", "the trajectory has no waypoints to export");
  const MapBounds& b = scenario.map.bounds;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec3& p = waypoints.points[i];
    if (!p.allFinite())
      throw InputError(scenario.source, "waypoints[" + std::to_string(i) + "]", "coordinates must be finite");
    // Outside the map the local tangent plane is no longer the scenario's frame (far enough
    // out it is not even on the Earth), so geodetic coordinates would be silently wrong.
    if (!b.contains(p.x(), p.y()) || std::abs(p.z()) > 1.0e5)
      throw InputError(scenario.source, "waypoints[" + std::to_string(i) + "]",
                       "lies outside the scenario's map (x, y) or beyond 100 km altitude");
  }
  auto check_zone = [&scenario](const NoFlyZone& zone, const std::string& field) {
    const bool circle = zone.shape == NoFlyZone::Shape::Circle;
    if (circle && !(zone.radius_m > 0.0 && std::isfinite(zone.radius_m)))
      throw InputError(scenario.source, field + ".radius_m", "must be a positive number of metres");
    if (!circle && no_fly_zone_ring(zone).size() < 3)
      throw InputError(scenario.source, field + ".polygon", "needs at least 3 distinct vertices");
  };
  for (std::size_t i = 0; i < scenario.map.no_fly_zones.size(); ++i)
    check_zone(scenario.map.no_fly_zones[i], "map.no_fly_zones[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < scenario.events.size(); ++i)
    if (scenario.events[i].no_fly_zone)
      check_zone(*scenario.events[i].no_fly_zone, "events[" + std::to_string(i) + "].no_fly_zone");

  ExportedMission mission;
  mission.name = scenario.name.empty() ? std::string("uavplan mission") : scenario.name;
  mission.origin = origin_or_default(scenario);
  mission.origin_is_default = !scenario.origin.has_value();
  mission.waypoints = waypoints;
  const FlyablePath path = make_flyable_path(waypoints.points, scenario.vehicle.turn_radii());
  mission.flyable = path.densify(flyable_step_m);
  for (const double t : path.tangent_m) mission.acceptance_radius_m.push_back(std::max(t, min_acceptance_radius_m));
  mission.start = scenario.start;
  mission.goal = scenario.goal;
  mission.cruise_speed_mps = scenario.vehicle.speed_mps;
  for (const auto& zone : scenario.map.no_fly_zones) mission.no_fly_zones.push_back({zone, false, 0.0});
  for (const auto& event : scenario.events) {
    if (event.no_fly_zone) mission.no_fly_zones.push_back({*event.no_fly_zone, true, event.appear_time_s});
  }
  return mission;
}

std::vector<Vec2> no_fly_zone_ring(const NoFlyZone& zone, int circle_vertices) {
  std::vector<Vec2> ring;
  if (zone.shape == NoFlyZone::Shape::Circle) {
    const int n = circle_vertices < 3 ? 3 : circle_vertices;
    ring.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * double(k) / double(n);
      ring.emplace_back(zone.centre + zone.radius_m * Vec2(std::cos(a), std::sin(a)));
    }
    return ring;
  }
  ring = zone.polygon;
  // Drop a closing vertex; formats that need closed rings close them themselves.
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  double twice_area = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  if (twice_area < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

}  // namespace uavplan
