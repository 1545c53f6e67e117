#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/trajectory.hpp"
#include "uavplan/core/vec.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/figure_format.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan::plot {

/// What a run's figures show, besides the map. The map passed alongside is the final
/// one: every pop-up threat and no-fly zone that was fused in flight is in it.
struct RunPlotData {
  std::string title;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  /// Planned before take-off, drawn red; may be empty (a `plan` run has only one path).
  Trajectory reference;
  /// Flown / replanned, drawn green.
  Trajectory flown;
  /// Final waypoints (detours spliced in); drawn as dots when present.
  std::vector<Vec3> waypoints;
  /// Where the vehicle was when each local replanning started.
  std::vector<Vec3> replan_positions;
  /// Names of the map's threats and no-fly zones that appeared in flight (drawn orange).
  std::vector<std::string> pop_up_names;
  double min_clearance_m = 40.0;
  Ceiling ceiling;
  std::string reference_label = "reference trajectory";
  std::string flown_label = "flown / replanned trajectory";
};

/// (a) 3D perspective view: shaded terrain, threat fields, buildings, no-fly zones, both
/// trajectories. (b) top view with elevation contours. (c) altitude profile along the
/// flown path. The format follows the extension (.png / .svg); files are written
/// atomically (nothing appears at `out` on failure). Throws std::runtime_error when the
/// file cannot be written, std::invalid_argument for an unknown extension.
void render_perspective_view(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                             FigureSize size = {});
void render_top_view(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                     FigureSize size = {});
void render_altitude_profile(const EquivalentDigitalMap& map, const RunPlotData& data, const std::filesystem::path& out,
                             FigureSize size = {});

/// All three into directory/{perspective,top,profile}.<ext> for each format (the
/// directory is created). Returns the files written, in that order.
std::vector<std::filesystem::path> draw_run_figures(const EquivalentDigitalMap& map, const RunPlotData& data,
                                                    const std::filesystem::path& directory,
                                                    std::span<const FigureFormat> formats, FigureSize size = {});

/// One side of a comparison: a run and the map it ended with.
struct ComparisonSide {
  const EquivalentDigitalMap& map;
  const RunPlotData& data;
  /// Shown under the panel, e.g. "length 43.1 km, J 51.2, replanning 12 ms".
  std::string summary;
};

/// Side by side (method A left, B right): 3D views above, top views below, one legend.
void draw_comparison_figure(const ComparisonSide& a, const ComparisonSide& b, const std::string& title,
                            const std::filesystem::path& out, FigureSize size = {1600, 1100});

}  // namespace uavplan::plot
