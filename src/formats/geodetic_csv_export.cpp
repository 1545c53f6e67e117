#include "uavplan/formats/geodetic_csv_export.hpp"

#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

Trajectory with_geodetic_columns(const ExportedMission& mission) {
  const LocalGeodeticFrame frame(mission.origin);
  const Trajectory& in = mission.waypoints;
  Trajectory out;
  out.points = in.points;
  out.extra_columns = in.extra_columns;
  for (const char* name : {"lat_deg", "lon_deg", "alt_amsl_m"}) out.extra_columns.emplace_back(name);
  const std::size_t old_columns = in.extra_columns.size();
  out.extra_values.reserve(in.size() * out.extra_columns.size());
  for (std::size_t row = 0; row < in.size(); ++row) {
    for (std::size_t c = 0; c < old_columns; ++c) out.extra_values.push_back(in.extra(row, c));
    const GeodeticPoint g = frame.to_geodetic(in.points[row]);
    out.extra_values.insert(out.extra_values.end(), {g.latitude_deg, g.longitude_deg, g.altitude_m});
  }
  return out;
}

void write_geodetic_csv(const std::filesystem::path& path, const ExportedMission& mission) {
  write_trajectory_csv(path, with_geodetic_columns(mission));
}

}  // namespace uavplan
