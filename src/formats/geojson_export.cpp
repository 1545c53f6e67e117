#include "uavplan/formats/geojson_export.hpp"

#include <cmath>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

namespace {

using nlohmann::json;

json position(const GeodeticPoint& g) { return json::array({g.longitude_deg, g.latitude_deg, g.altitude_m}); }

json band_end(double local_m, double origin_altitude_m) {
  return std::isfinite(local_m) ? json(local_m + origin_altitude_m) : json(nullptr);
}

json feature(json geometry, json properties) {
  return {{"type", "Feature"}, {"geometry", std::move(geometry)}, {"properties", std::move(properties)}};
}

json zone_feature(const LocalGeodeticFrame& frame, const MissionNoFlyZone& entry) {
  const NoFlyZone& zone = entry.zone;
  const auto ring = no_fly_zone_ring(zone);
  json coordinates = json::array();
  for (std::size_t k = 0; k <= ring.size(); ++k) {
    const Vec2& v = ring[k % ring.size()];
    const GeodeticPoint g = frame.to_geodetic(Vec3(v.x(), v.y(), 0.0));
    coordinates.push_back({g.longitude_deg, g.latitude_deg});
  }
  const double alt0 = frame.origin().altitude_m;
  json properties = {{"kind", "no_fly_zone"},
                     {"name", zone.name},
                     {"shape", zone.shape == NoFlyZone::Shape::Circle ? "circle" : "polygon"},
                     {"floor_amsl_m", band_end(zone.floor_m, alt0)},
                     {"ceiling_amsl_m", band_end(zone.ceiling_m, alt0)},
                     {"pop_up", entry.pop_up}};
  if (entry.pop_up) properties["appear_time_s"] = entry.appear_time_s;
  if (zone.shape == NoFlyZone::Shape::Circle) {
    const GeodeticPoint c = frame.to_geodetic(Vec3(zone.centre.x(), zone.centre.y(), 0.0));
    properties["center_lon_lat"] = {c.longitude_deg, c.latitude_deg};
    properties["radius_m"] = zone.radius_m;
  }
  return feature({{"type", "Polygon"}, {"coordinates", json::array({coordinates})}}, std::move(properties));
}

}  // namespace

json geojson_feature_collection(const ExportedMission& mission) {
  const LocalGeodeticFrame frame(mission.origin);
  json line = json::array();
  // The flyable path (fillets and pitch transitions), densified: what is flown.
  for (const Vec3& p : mission.flyable) line.push_back(position(frame.to_geodetic(p)));

  json features = json::array();
  features.push_back(
      feature({{"type", "LineString"}, {"coordinates", line}}, {{"kind", "trajectory"},
                                                                {"name", mission.name},
                                                                {"waypoint_count", mission.waypoints.size()},
                                                                {"length_m", polyline_length_m(mission.flyable)},
                                                                {"densified_every_m", flyable_step_m},
                                                                {"cruise_speed_mps", mission.cruise_speed_mps},
                                                                {"altitude_reference", "AMSL"}}));
  features.push_back(feature({{"type", "Point"}, {"coordinates", position(frame.to_geodetic(mission.start))}},
                             {{"kind", "start"}, {"name", "Start"}}));
  features.push_back(feature({{"type", "Point"}, {"coordinates", position(frame.to_geodetic(mission.goal))}},
                             {{"kind", "goal"}, {"name", "Goal"}}));
  for (const auto& entry : mission.no_fly_zones) features.push_back(zone_feature(frame, entry));

  // A foreign member (RFC 7946 §6.1): how to get back to the local frame.
  json origin = {{"latitude_deg", mission.origin.latitude_deg},
                 {"longitude_deg", mission.origin.longitude_deg},
                 {"altitude_m", mission.origin.altitude_m},
                 {"is_default", mission.origin_is_default},
                 {"local_frame", frame.proj_string()}};
  return {{"type", "FeatureCollection"}, {"uavplan_origin", origin}, {"features", features}};
}

std::string format_geojson(const ExportedMission& mission) {
  return geojson_feature_collection(mission).dump(2) + "\n";
}

void write_geojson(const std::filesystem::path& path, const ExportedMission& mission) {
  write_file_atomically(path, format_geojson(mission));
}

}  // namespace uavplan
