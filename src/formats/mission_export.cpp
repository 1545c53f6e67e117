#include "uavplan/formats/mission_export.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/geodetic_csv_export.hpp"
#include "uavplan/formats/geojson_export.hpp"
#include "uavplan/formats/kml_export.hpp"
#include "uavplan/formats/qgc_plan_export.hpp"
#include "uavplan/formats/wpl_export.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {

namespace {

constexpr std::array<MissionFormat, 5> formats = {MissionFormat::QgcPlan, MissionFormat::Wpl, MissionFormat::Kml,
                                                  MissionFormat::GeoJson, MissionFormat::Csv};

}  // namespace

std::span<const MissionFormat> all_mission_formats() noexcept { return formats; }

std::string_view mission_format_name(MissionFormat format) noexcept {
  switch (format) {
    case MissionFormat::QgcPlan: return "qgc-plan";
    case MissionFormat::Wpl: return "wpl";
    case MissionFormat::Kml: return "kml";
    case MissionFormat::GeoJson: return "geojson";
    case MissionFormat::Csv: return "csv";
  }
  return "?";
}

std::string_view mission_file_name(MissionFormat format) noexcept {
  switch (format) {
    case MissionFormat::QgcPlan: return "mission.plan";
    case MissionFormat::Wpl: return "mission.waypoints";
    case MissionFormat::Kml: return "mission.kml";
    case MissionFormat::GeoJson: return "mission.geojson";
    case MissionFormat::Csv: return "mission.csv";
  }
  return "mission";
}

MissionFormat parse_mission_format(std::string_view name) {
  for (const MissionFormat f : formats)
    if (mission_format_name(f) == name) return f;
  throw InputError("", "format",
                   "unknown format '" + std::string(name) + "' (expected qgc-plan, wpl, kml, geojson, csv or all)");
}

std::vector<MissionFormat> parse_mission_formats(const std::vector<std::string>& names) {
  std::vector<MissionFormat> out;
  auto add = [&out](MissionFormat f) {
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  };
  for (const auto& name : names) {
    if (name == "all") {
      for (const MissionFormat f : formats) add(f);
    } else {
      add(parse_mission_format(name));
    }
  }
  return out;
}

std::filesystem::path export_mission(const ExportedMission& mission, MissionFormat format,
                                     const std::filesystem::path& out_dir) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw InputError(out_dir.string(), "out_dir", "cannot create the directory: " + error.message());
  const std::filesystem::path path = out_dir / mission_file_name(format);
  switch (format) {
    case MissionFormat::QgcPlan: write_qgc_plan(path, mission); break;
    case MissionFormat::Wpl: write_wpl(path, mission); break;
    case MissionFormat::Kml: write_kml(path, mission); break;
    case MissionFormat::GeoJson: write_geojson(path, mission); break;
    case MissionFormat::Csv: write_geodetic_csv(path, mission); break;
  }
  return path;
}

std::vector<std::filesystem::path> export_mission(const Scenario& scenario, const Trajectory& waypoints,
                                                  std::string_view format, const std::filesystem::path& out_dir) {
  const auto chosen = parse_mission_formats({std::string(format)});
  const ExportedMission mission = make_mission(scenario, waypoints);
  std::vector<std::filesystem::path> written;
  for (const MissionFormat f : chosen) written.push_back(export_mission(mission, f, out_dir));
  return written;
}

std::string default_origin_warning(const Scenario& scenario) {
  if (scenario.origin) return {};
  const GeoOrigin o = default_geo_origin();
  char text[256];
  std::snprintf(text, sizeof text,
                "scenario '%s' has no origin; geodetic coordinates use the default origin "
                "%.6f N, %.6f E, %.1f m AMSL (docs/exports.md)",
                scenario.source.c_str(), o.latitude_deg, o.longitude_deg, o.altitude_m);
  return text;
}

}  // namespace uavplan
