#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

/// Height above the highest waypoint to which a zone without a ceiling is drawn: KML
/// cannot draw an unbounded prism.
inline constexpr double kml_open_ceiling_margin_m = 500.0;

/// KML 2.2 document for Google Earth: the waypoints as a LineString with altitudeMode
/// absolute (lon,lat,alt AMSL), Placemarks for start and goal, and a folder with the
/// no-fly zones drawn as their altitude band: an extruded Polygon at the ceiling when the
/// zone starts at the ground, otherwise a MultiGeometry prism (floor, ceiling and
/// walls). Floor and ceiling are also given as ExtendedData. Circles become regular
/// polygons of circle_polygon_vertices vertices.
std::string format_kml(const ExportedMission& mission);
/// Written atomically.
void write_kml(const std::filesystem::path& path, const ExportedMission& mission);

/// Text with &, <, >, " and ' replaced by their XML entities.
std::string xml_escape(std::string_view text);

}  // namespace uavplan
