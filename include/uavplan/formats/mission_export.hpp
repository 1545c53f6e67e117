#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/formats/exported_mission.hpp"

namespace uavplan {

struct Scenario;

/// The mission file formats of SPEC §10.
enum class MissionFormat { QgcPlan, Wpl, Kml, GeoJson, Csv };

/// Every format, in the order "all" writes them.
std::span<const MissionFormat> all_mission_formats() noexcept;
/// The name used on the command line: qgc-plan, wpl, kml, geojson, csv.
std::string_view mission_format_name(MissionFormat format) noexcept;
/// File name inside the output directory: mission.plan, mission.waypoints, mission.kml,
/// mission.geojson, mission.csv.
std::string_view mission_file_name(MissionFormat format) noexcept;

/// Throws InputError(field "format") for an unknown name.
MissionFormat parse_mission_format(std::string_view name);
/// Names in order, "all" expanding to every format; duplicates are dropped.
std::vector<MissionFormat> parse_mission_formats(const std::vector<std::string>& names);

/// Writes one file into out_dir (created if missing) and returns its path.
std::filesystem::path export_mission(const ExportedMission& mission, MissionFormat format,
                                     const std::filesystem::path& out_dir);

/// The entry point for `--export FORMAT` on run/plan and for `uavplan export`: the
/// scenario's no-fly zones (static and pop-up) and origin (or the default one) with the
/// run's final waypoints. `format` is a name or "all". Returns the files written.
std::vector<std::filesystem::path> export_mission(const Scenario& scenario, const Trajectory& waypoints,
                                                  std::string_view format, const std::filesystem::path& out_dir);

/// The warning a command prints when the scenario has no origin (the default one is
/// used), or an empty string when it has one.
std::string default_origin_warning(const Scenario& scenario);

}  // namespace uavplan
