#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

/// RFC 7946 FeatureCollection: the waypoints as a LineString of [lon, lat, alt], Points
/// for start and goal, and one Polygon (closed, counter-clockwise, [lon, lat]) per no-fly
/// zone with its altitude band in the properties (null for an open end); circles become
/// regular polygons of circle_polygon_vertices vertices. The third coordinate is the
/// altitude AMSL (origin altitude + z), not an ellipsoidal height (docs/exports.md).
nlohmann::json geojson_feature_collection(const ExportedMission& mission);
std::string format_geojson(const ExportedMission& mission);
/// Written atomically.
void write_geojson(const std::filesystem::path& path, const ExportedMission& mission);

}  // namespace uavplan
