#pragma once
// `--export FORMAT` for commands that write a run directory (plan, run): the same files
// `uavplan export DIR --format FORMAT` writes, from the directory just written.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace uavplan {
struct Scenario;
}

namespace uavplan::cli {

/// Adds `--export FORMAT` (qgc-plan, wpl, kml, geojson, csv or all; repeatable or
/// comma-separated) to a command.
void add_export_option(CLI::App& command, std::vector<std::string>& formats);

/// Throws InputError for an unknown format name; call before the long work starts.
void check_export_formats(const std::vector<std::string>& formats);

/// Writes the mission files of a finished run directory (DIR/scenario.yaml and
/// DIR/waypoints.csv, else DIR/trajectory.csv) into out_dir (default: DIR) and prints
/// their paths; does nothing when `formats` is empty. Warns when the default origin is used.
void export_run_directory(const std::filesystem::path& dir, const std::vector<std::string>& formats,
                          const std::filesystem::path& out_dir = {});
/// The same for the scenario the command has already loaded (the one DIR/scenario.yaml
/// holds): the command's map and raster are not read a second time.
void export_run_directory(const std::filesystem::path& dir, const std::vector<std::string>& formats,
                          const Scenario& scenario, const std::filesystem::path& out_dir = {});

}  // namespace uavplan::cli
