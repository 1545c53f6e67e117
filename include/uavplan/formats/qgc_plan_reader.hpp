#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/geo/local_geodetic_frame.hpp"

namespace uavplan {

/// One MAVLink mission item of a .plan; params are p1..p4, lat, lon, alt with NaN where
/// the file has null.
struct QgcMissionItem {
  int command = 0;
  int frame = 0;
  std::array<double, 7> params{};
  bool auto_continue = true;
  int do_jump_id = 0;
};

struct QgcGeofenceCircle {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double radius_m = 0.0;
  bool inclusion = false;
};

struct QgcGeofencePolygon {
  /// [lat, lon] pairs as the file holds them.
  std::vector<std::array<double, 2>> vertices;
  bool inclusion = false;
};

/// The parts of a QGroundControl plan uavplan uses. ComplexItems (surveys) contribute
/// the SimpleItems of their TransectStyleComplexItem.Items, in order.
struct QgcPlan {
  int firmware_type = 0;
  int vehicle_type = 0;
  double cruise_speed_mps = 0.0;
  double hover_speed_mps = 0.0;
  GeodeticPoint planned_home;
  std::vector<QgcMissionItem> items;
  std::vector<QgcGeofencePolygon> fence_polygons;
  std::vector<QgcGeofenceCircle> fence_circles;
};

/// Reads a .plan (fileType "Plan", version 1, mission version 2). Anything else, a
/// missing key or a wrong type throws InputError naming the file and the JSON path.
QgcPlan read_qgc_plan(const std::filesystem::path& path);
QgcPlan parse_qgc_plan(std::string_view text, const std::string& source_name);

}  // namespace uavplan
