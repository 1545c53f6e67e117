#pragma once
#include <filesystem>
#include <string>

#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

/// MAVLink "QGC WPL 110" text as QGroundControl and Mission Planner read it: one line
/// per item, 12 TAB-separated fields (seq current frame command p1 p2 p3 p4 lat lon alt
/// autocontinue). Item 0 is home (the first waypoint, current = 1) in frame 0; then one
/// NAV_WAYPOINT (16) per waypoint in frame 0 (MAV_FRAME_GLOBAL, altitude AMSL).
/// Latitude and longitude with 8 decimals (about 1 mm), the rest with 6, LF line ends.
std::string format_wpl(const ExportedMission& mission);
/// Written atomically.
void write_wpl(const std::filesystem::path& path, const ExportedMission& mission);

}  // namespace uavplan
