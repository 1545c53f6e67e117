#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "interruption.hpp"
#include "option_errors.hpp"
#include "run_directory_export.hpp"
#include "uavplan/core/input_error.hpp"
#include "uavplan/formats/mission_export.hpp"
#include "uavplan/formats/trajectory_csv.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/scenario_io/scenario_loader.hpp"

namespace uavplan::cli {

namespace {

struct ExportOptions {
  std::string run_dir;
  std::vector<std::string> formats;
  std::string out_dir;
};

// `run` writes the final waypoints (detours spliced in); `plan` only the trajectory.
std::filesystem::path waypoint_file(const std::filesystem::path& dir) {
  for (const char* name : {"waypoints.csv", "trajectory.csv"}) {
    if (std::filesystem::is_regular_file(dir / name)) return dir / name;
  }
  throw InputError(dir.string(), "waypoints.csv",
                   "missing: the run directory holds neither waypoints.csv (from `run`) nor "
                   "trajectory.csv (from `plan`)");
}

}  // namespace

void add_export_option(CLI::App& command, std::vector<std::string>& formats) {
  command
      .add_option("--export", formats,
                  "also write mission files into the run directory: qgc-plan, wpl, kml, geojson, "
                  "csv or all (repeatable or comma-separated)")
      ->delimiter(',');
}

void check_export_formats(const std::vector<std::string>& formats) {
  try {
    (void)parse_mission_formats(formats);
  } catch (const InputError& e) { throw InputError("", "--export", e.reason()); }
}

void export_run_directory(const std::filesystem::path& dir, const std::vector<std::string>& formats,
                          const std::filesystem::path& out_dir) {
  if (formats.empty()) return;
  const std::filesystem::path scenario_path = dir / "scenario.yaml";
  if (!std::filesystem::is_regular_file(scenario_path))
    throw InputError(scenario_path.string(), "", "missing: the run directory must hold scenario.yaml");
  (void)parse_mission_formats(formats);  // before the scenario (and its raster) is read
  export_run_directory(dir, formats, load_scenario_file(scenario_path), out_dir);
}

void export_run_directory(const std::filesystem::path& dir, const std::vector<std::string>& formats,
                          const Scenario& scenario, const std::filesystem::path& out_dir) {
  if (formats.empty()) return;
  const auto chosen = parse_mission_formats(formats);
  const Trajectory waypoints = read_trajectory_csv(waypoint_file(dir));
  if (const std::string warning = default_origin_warning(scenario); !warning.empty())
    std::cerr << "uavplan: warning: " << warning << '\n';
  const ExportedMission mission = make_mission(scenario, waypoints);
  for (const MissionFormat format : chosen) {
    throw_if_interrupted();
    const std::filesystem::path written = naming_options(
        {{"out_dir", "--out"}}, [&] { return export_mission(mission, format, out_dir.empty() ? dir : out_dir); });
    std::cout << written.string() << '\n';
  }
}

void add_export_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export",
                                 "write a run's final waypoints as mission files (QGroundControl .plan, QGC WPL 110, "
                                 "KML, GeoJSON, CSV with lat/lon)");
  cmd->add_option("DIR", options->run_dir, "run directory (scenario.yaml + waypoints.csv or trajectory.csv)")
      ->required();
  cmd->add_option("--format", options->formats,
                  "qgc-plan, wpl, kml, geojson, csv or all; repeatable or comma-separated")
      ->required()
      ->delimiter(',');
  cmd->add_option("--out", options->out_dir, "output directory (default: DIR)");
  cmd->callback([options, &context] {
    if (!std::filesystem::is_directory(options->run_dir))
      throw InputError(options->run_dir, "", "not a directory (expected a run directory from plan/run)");
    install_interrupt_handlers();
    // The files this export writes: an export that does not finish removes all of them
    // (each is replaced atomically, so until then they are the earlier export's), and no
    // mission file is left from an earlier export beside half of this one's.
    const std::filesystem::path out = options->out_dir.empty() ? options->run_dir : options->out_dir;
    OwnedOutputs owned(out, {});
    const auto formats =
        naming_options({{"format", "--format"}}, [&] { return parse_mission_formats(options->formats); });
    for (const MissionFormat format : formats) owned.add(out / mission_file_name(format));
    export_run_directory(options->run_dir, options->formats, options->out_dir);
    owned.keep();
    context.exit_code = 0;
  });
}

}  // namespace uavplan::cli
