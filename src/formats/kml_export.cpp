#include "uavplan/formats/kml_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

namespace {

void append_coordinate(std::string& out, const GeodeticPoint& g) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.9f,%.9f,%.3f", g.longitude_deg, g.latitude_deg, g.altitude_m);
  out += buffer;
}

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

/// A closed ring at one altitude, in KML's lon,lat,alt order.
std::string ring_coordinates(const LocalGeodeticFrame& frame, const std::vector<Vec2>& ring, double z) {
  std::string out;
  for (std::size_t k = 0; k <= ring.size(); ++k) {
    const Vec2& v = ring[k % ring.size()];
    if (k > 0) out += ' ';
    append_coordinate(out, frame.to_geodetic(Vec3(v.x(), v.y(), z)));
  }
  return out;
}

std::string polygon(const std::string& coordinates, bool extrude) {
  return std::string("<Polygon><extrude>") + (extrude ? "1" : "0") +
         "</extrude><altitudeMode>absolute</altitudeMode><outerBoundaryIs><LinearRing>"
         "<coordinates>" +
         coordinates + "</coordinates></LinearRing></outerBoundaryIs></Polygon>";
}

std::string zone_geometry(const LocalGeodeticFrame& frame, const NoFlyZone& zone, double top) {
  const std::vector<Vec2> ring = no_fly_zone_ring(zone);
  if (!std::isfinite(zone.floor_m)) return polygon(ring_coordinates(frame, ring, top), true);
  std::string out = "<MultiGeometry>";
  out += polygon(ring_coordinates(frame, ring, zone.floor_m), false);
  out += polygon(ring_coordinates(frame, ring, top), false);
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2& a = ring[k];
    const Vec2& b = ring[(k + 1) % ring.size()];
    std::string wall;
    for (const Vec3& p : {Vec3(a.x(), a.y(), zone.floor_m), Vec3(b.x(), b.y(), zone.floor_m), Vec3(b.x(), b.y(), top),
                          Vec3(a.x(), a.y(), top), Vec3(a.x(), a.y(), zone.floor_m)}) {
      if (!wall.empty()) wall += ' ';
      append_coordinate(wall, frame.to_geodetic(p));
    }
    out += polygon(wall, false);
  }
  return out + "</MultiGeometry>";
}

void append_point(std::string& out, const LocalGeodeticFrame& frame, const char* name, const Vec3& p) {
  out += "<Placemark><name>";
  out += name;
  out +=
      "</name><styleUrl>#endpoint</styleUrl><Point><altitudeMode>absolute</altitudeMode>"
      "<coordinates>";
  append_coordinate(out, frame.to_geodetic(p));
  out += "</coordinates></Point></Placemark>\n";
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format_kml(const ExportedMission& mission) {
  const LocalGeodeticFrame frame(mission.origin);
  double highest = std::max(mission.start.z(), mission.goal.z());
  // The flyable path never rises above its highest waypoint (a pitch transition lies
  // between the altitudes at its ends, or below over a crest).
  for (const Vec3& p : mission.waypoints.points) highest = std::max(highest, p.z());

  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>";
  out += xml_escape(mission.name);
  out += "</name>\n<description>";
  char origin[200];
  std::snprintf(origin, sizeof origin,
                "uavplan mission. Local origin %.9f N, %.9f E, %.3f m AMSL%s. Altitudes are AMSL.",
                mission.origin.latitude_deg, mission.origin.longitude_deg, mission.origin.altitude_m,
                mission.origin_is_default ? " (default origin)" : "");
  out += xml_escape(origin);
  out +=
      "</description>\n"
      "<Style id=\"trajectory\"><LineStyle><color>ff00c000</color><width>3</width>"
      "</LineStyle></Style>\n"
      "<Style id=\"endpoint\"><IconStyle><scale>1.1</scale></IconStyle></Style>\n"
      "<Style id=\"no_fly_zone\"><LineStyle><color>ff0000ff</color><width>2</width>"
      "</LineStyle><PolyStyle><color>550000ff</color></PolyStyle></Style>\n"
      "<Placemark><name>Trajectory</name><styleUrl>#trajectory</styleUrl>"
      "<LineString><extrude>0</extrude><tessellate>0</tessellate>"
      "<altitudeMode>absolute</altitudeMode><coordinates>";
  // The flyable path (fillets and pitch transitions), densified: what is flown.
  for (std::size_t i = 0; i < mission.flyable.size(); ++i) {
    if (i > 0) out += ' ';
    append_coordinate(out, frame.to_geodetic(mission.flyable[i]));
  }
  out += "</coordinates></LineString></Placemark>\n";
  append_point(out, frame, "Start", mission.start);
  append_point(out, frame, "Goal", mission.goal);

  out += "<Folder><name>No-fly zones</name>\n";
  for (const auto& entry : mission.no_fly_zones) {
    const NoFlyZone& zone = entry.zone;
    const double floor_shown = std::isfinite(zone.floor_m) ? zone.floor_m : highest;
    const double top =
        std::isfinite(zone.ceiling_m) ? zone.ceiling_m : std::max(highest, floor_shown) + kml_open_ceiling_margin_m;
    out += "<Placemark><name>";
    out += xml_escape(zone.name.empty() ? std::string("no-fly zone") : zone.name);
    out += "</name><styleUrl>#no_fly_zone</styleUrl><ExtendedData>";
    auto data = [&out](const char* key, const std::string& value) {
      out += std::string("<Data name=\"") + key + "\"><value>" + xml_escape(value) + "</value></Data>";
    };
    data("floor_m", format_number(zone.floor_m));
    data("ceiling_m", format_number(zone.ceiling_m));
    data("pop_up", entry.pop_up ? "true" : "false");
    if (entry.pop_up) data("appear_time_s", format_number(entry.appear_time_s));
    out += "</ExtendedData>";
    out += zone_geometry(frame, zone, top);
    out += "</Placemark>\n";
  }
  out += "</Folder>\n</Document>\n</kml>\n";
  return out;
}

void write_kml(const std::filesystem::path& path, const ExportedMission& mission) {
  write_file_atomically(path, format_kml(mission));
}

}  // namespace uavplan
