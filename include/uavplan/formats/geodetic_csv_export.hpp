#pragma once
#include <filesystem>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

/// The waypoints with lat_deg, lon_deg, alt_amsl_m appended to their columns (x, y, z
/// first, any extra columns kept), in the trajectory CSV format of trajectory_csv.hpp.
Trajectory with_geodetic_columns(const ExportedMission& mission);
/// Written atomically, full double precision.
void write_geodetic_csv(const std::filesystem::path& path, const ExportedMission& mission);

}  // namespace uavplan
