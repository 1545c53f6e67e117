#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/figure_format.hpp"
#include "uavplan/plot/run_figures.hpp"
#include "uavplan/scenario/scenario.hpp"
#include "uavplan/sim/mission_runner.hpp"

namespace uavplan::plot {

/// What a mission run in memory gives the figures: the map it ended with (the initial
/// map when nothing was flown) and the paths, events and limits to draw.
struct MissionFigureInput {
  std::shared_ptr<const EquivalentDigitalMap> map;
  RunPlotData data;
  /// One line: flown length, J, replanning latency, validator verdict.
  std::string summary;
};

MissionFigureInput mission_figure_input(const Scenario& scenario, const MissionRun& run, const std::string& title);

/// The side-by-side figure of two methods on one scene (`uavplan compare --plot`).
void draw_mission_comparison(const Scenario& scenario, const MissionRun& a, const std::string& label_a,
                             const MissionRun& b, const std::string& label_b, const std::filesystem::path& out,
                             FigureSize size = {1600, 1100});

}  // namespace uavplan::plot
