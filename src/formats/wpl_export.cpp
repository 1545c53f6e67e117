#include "uavplan/formats/wpl_export.hpp"

#include <cstdio>

#include "uavplan/core/atomic_file.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

namespace {

constexpr int mav_cmd_nav_waypoint = 16;
constexpr int mav_frame_global = 0;

void append_item(std::string& out, std::size_t seq, int current, const GeodeticPoint& g, double acceptance_radius_m) {
  // p2 is the acceptance radius: where the certified path leaves the leg for its fillet.
  constexpr const char* layout = "%zu\t%d\t%d\t%d\t0.000000\t%.6f\t0.000000\t0.000000\t%.8f\t%.8f\t%.6f\t1\n";
  // Sized from snprintf's own count, so no value can truncate a row.
  const int n = std::snprintf(nullptr, 0, layout, seq, current, mav_frame_global, mav_cmd_nav_waypoint,
                              acceptance_radius_m, g.latitude_deg, g.longitude_deg, g.altitude_m);
  std::string line(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(line.data(), line.size(), layout, seq, current, mav_frame_global, mav_cmd_nav_waypoint,
                acceptance_radius_m, g.latitude_deg, g.longitude_deg, g.altitude_m);
  line.pop_back();
  out += line;
}

}  // namespace

std::string format_wpl(const ExportedMission& mission) {
  const LocalGeodeticFrame frame(mission.origin);
  std::string out = "QGC WPL 110\n";
  append_item(out, 0, 1, frame.to_geodetic(mission.waypoints.points.front()), 0.0);
  for (std::size_t i = 0; i < mission.waypoints.size(); ++i)
    append_item(out, i + 1, 0, frame.to_geodetic(mission.waypoints.points[i]), mission.acceptance_radius_m.at(i));
  return out;
}

void write_wpl(const std::filesystem::path& path, const ExportedMission& mission) {
  write_file_atomically(path, format_wpl(mission));
}

}  // namespace uavplan
