#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/figure_format.hpp"
#include "uavplan/plot/run_figures.hpp"

namespace uavplan::plot {

/// A finished run (or plan) directory read back for drawing.
struct RunDirectoryContents {
  std::unique_ptr<EquivalentDigitalMap> map;
  RunPlotData data;
};

/// Reads DIR/scenario.yaml, DIR/reference.csv, DIR/trajectory.csv, DIR/waypoints.csv and
/// DIR/events.json (the last two optional). The map is the scenario's with the pop-up
/// events fused that events.json lists under "detections" (the map the flight ended
/// with), or every event when there is no events.json; "replans"[].position gives the
/// replanning markers. A plan directory (no reference.csv) shows trajectory.csv as the
/// planned reference.
/// Throws InputError naming the file for a missing or malformed input.
RunDirectoryContents load_run_directory(const std::filesystem::path& directory);

/// load_run_directory + draw_run_figures into DIR/figures/.
std::vector<std::filesystem::path> plot_run_directory(const std::filesystem::path& directory,
                                                      std::span<const FigureFormat> formats, FigureSize size = {});

}  // namespace uavplan::plot
