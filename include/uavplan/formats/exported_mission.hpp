#pragma once
#include <string>
#include <vector>

#include "uavplan/core/geo_origin.hpp"
#include "uavplan/core/trajectory.hpp"
#include "uavplan/core/vec.hpp"
#include "uavplan/map/no_fly_zone.hpp"

namespace uavplan {

struct Scenario;

/// A no-fly zone as the exports show it, with where it came from.
struct MissionNoFlyZone {
  NoFlyZone zone;
  /// True for a zone declared in flight (a scenario event), false for a static one.
  bool pop_up = false;
  double appear_time_s = 0.0;
};

/// Everything the mission exporters need, gathered once from a scenario and a run's final
/// waypoints, all in the local frame; each exporter converts through the origin.
struct ExportedMission {
  std::string name;
  GeoOrigin origin;
  /// The scenario had no origin and default_geo_origin() stands in for it.
  bool origin_is_default = false;
  /// Final waypoints, local frame; extra columns are kept for the CSV export.
  Trajectory waypoints;
  /// What is flown along them (SPEC §4.1): the flyable path with the vehicle's turn radii,
  /// densified every flyable_step_m for the formats that draw a line (KML, GeoJSON).
  std::vector<Vec3> flyable;
  /// Per waypoint, where the vehicle leaves the leg for its fillet: the fillet's tangent
  /// length, at least min_acceptance_radius_m. QGroundControl / MAVLink missions keep the
  /// waypoints and carry this as their acceptance radius.
  std::vector<double> acceptance_radius_m;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  double cruise_speed_mps = 0.0;
  /// Static zones first, then the pop-up ones in event order.
  std::vector<MissionNoFlyZone> no_fly_zones;
};

/// Spacing of ExportedMission::flyable, metres.
inline constexpr double flyable_step_m = 10.0;
/// Smallest acceptance radius written (a waypoint without a turn still needs one).
inline constexpr double min_acceptance_radius_m = 5.0;

/// Throws InputError when the waypoints are empty or not finite.
ExportedMission make_mission(const Scenario& scenario, const Trajectory& waypoints);

/// Vertices used for a circular zone when a format needs a polygon.
inline constexpr int circle_polygon_vertices = 64;

/// The zone's footprint as an open, counter-clockwise ring (east/north), circles as a
/// regular polygon with `circle_vertices` vertices on the circle.
std::vector<Vec2> no_fly_zone_ring(const NoFlyZone& zone, int circle_vertices = circle_polygon_vertices);

}  // namespace uavplan
