#include "uavplan/formats/qgc_plan_export.hpp"

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

namespace {

constexpr int mav_cmd_nav_waypoint = 16;
constexpr int mav_frame_global = 0;
// QGroundControlQmlGlobal::AltMode: 1 relative, 2 absolute (MAV_FRAME_GLOBAL).
constexpr int qgc_altitude_mode_absolute = 2;

nlohmann::json waypoint_item(const GeodeticPoint& g, int jump_id, double acceptance_radius_m) {
  nlohmann::json item;
  item["AMSLAltAboveTerrain"] = nullptr;
  item["Altitude"] = g.altitude_m;
  item["AltitudeMode"] = qgc_altitude_mode_absolute;
  item["autoContinue"] = true;
  item["command"] = mav_cmd_nav_waypoint;
  item["doJumpId"] = jump_id;
  item["frame"] = mav_frame_global;
  // hold time, acceptance radius, pass radius, yaw (NaN: keep heading), lat, lon, alt.
  // The acceptance radius is where the certified path leaves the leg for its fillet.
  item["params"] =
      nlohmann::json::array({0, acceptance_radius_m, 0, nullptr, g.latitude_deg, g.longitude_deg, g.altitude_m});
  item["type"] = "SimpleItem";
  return item;
}

nlohmann::json geofence(const ExportedMission& mission, const LocalGeodeticFrame& frame) {
  nlohmann::json polygons = nlohmann::json::array();
  nlohmann::json circles = nlohmann::json::array();
  for (const auto& entry : mission.no_fly_zones) {
    const NoFlyZone& zone = entry.zone;
    if (zone.shape == NoFlyZone::Shape::Circle) {
      const GeodeticPoint c = frame.to_geodetic(Vec3(zone.centre.x(), zone.centre.y(), 0.0));
      circles.push_back({{"circle", {{"center", {c.latitude_deg, c.longitude_deg}}, {"radius", zone.radius_m}}},
                         {"inclusion", false},
                         {"version", 1}});
    } else {
      nlohmann::json ring = nlohmann::json::array();
      for (const Vec2& v : no_fly_zone_ring(zone)) {
        const GeodeticPoint g = frame.to_geodetic(Vec3(v.x(), v.y(), 0.0));
        ring.push_back({g.latitude_deg, g.longitude_deg});
      }
      polygons.push_back({{"inclusion", false}, {"polygon", ring}, {"version", 1}});
    }
  }
  return {{"circles", circles}, {"polygons", polygons}, {"version", 2}};
}

}  // namespace

nlohmann::json qgc_plan_json(const ExportedMission& mission, const QgcPlanOptions& options) {
  const LocalGeodeticFrame frame(mission.origin);
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i)
    items.push_back(
        waypoint_item(frame.to_geodetic(mission.waypoints.points[i]), int(i) + 1, mission.acceptance_radius_m.at(i)));
  const GeodeticPoint home = frame.to_geodetic(mission.waypoints.points.front());

  nlohmann::json plan;
  plan["fileType"] = "Plan";
  plan["geoFence"] = geofence(mission, frame);
  plan["groundStation"] = "QGroundControl";
  plan["mission"] = {{"cruiseSpeed", mission.cruise_speed_mps},
                     {"firmwareType", options.firmware_type},
                     {"globalPlanAltitudeMode", qgc_altitude_mode_absolute},
                     // A constant-speed vehicle: the same speed whichever vehicle type QGC assumes.
                     {"hoverSpeed", mission.cruise_speed_mps},
                     {"items", items},
                     {"plannedHomePosition", {home.latitude_deg, home.longitude_deg, home.altitude_m}},
                     {"vehicleType", options.vehicle_type},
                     {"version", 2}};
  plan["rallyPoints"] = {{"points", nlohmann::json::array()}, {"version", 2}};
  plan["version"] = 1;
  return plan;
}

std::string format_qgc_plan(const ExportedMission& mission, const QgcPlanOptions& options) {
  return qgc_plan_json(mission, options).dump(4) + "\n";
}

void write_qgc_plan(const std::filesystem::path& path, const ExportedMission& mission, const QgcPlanOptions& options) {
  write_file_atomically(path, format_qgc_plan(mission, options));
}

}  // namespace uavplan
