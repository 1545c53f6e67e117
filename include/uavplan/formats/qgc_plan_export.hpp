#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

/// Vehicle description written into the .plan; QGroundControl uses it to pick its
/// firmware plugin and to estimate flight time.
struct QgcPlanOptions {
  /// MAV_AUTOPILOT: 12 = PX4, 3 = ArduPilot, 0 = generic.
  int firmware_type = 12;
  /// MAV_TYPE: 1 = fixed wing (the paper's constant-speed vehicle), 2 = quadrotor.
  int vehicle_type = 1;
};

/// QGroundControl plan (fileType "Plan", version 1; mission version 2): one SimpleItem
/// NAV_WAYPOINT (16) per waypoint in MAV_FRAME_GLOBAL (0, altitude AMSL) with
/// AltitudeMode 2 (absolute), planned home at the first waypoint, the no-fly zones as
/// exclusion geofence polygons and circles, no rally points. Altitude bands of the zones
/// have no place in a QGC geofence and are dropped (docs/exports.md).
nlohmann::json qgc_plan_json(const ExportedMission& mission, const QgcPlanOptions& options = {});
/// The JSON text, indented by 4 as QGroundControl writes it.
std::string format_qgc_plan(const ExportedMission& mission, const QgcPlanOptions& options = {});
/// Written atomically.
void write_qgc_plan(const std::filesystem::path& path, const ExportedMission& mission,
                    const QgcPlanOptions& options = {});

}  // namespace uavplan
