#pragma once
#include <string>
#include <vector>

#include "legend.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/figure_format.hpp"
#include "uavplan/plot/run_figures.hpp"

namespace uavplan::plot {

/// Height range a figure must show: ground, threat domes, buildings, both paths, the
/// ceiling when it is finite and above the datum.
struct SceneExtent {
  double z_low_m = 0.0;
  double z_high_m = 1.0;
  double ground_low_m = 0.0;
  double ground_high_m = 1.0;
};
SceneExtent scene_extent(const EquivalentDigitalMap& map, const RunPlotData& data);

bool is_pop_up(const RunPlotData& data, const std::string& name);

/// Colour of a threat or no-fly zone: orange when it appeared in flight.
RgbColour threat_colour(const RunPlotData& data, const std::string& name);
RgbColour zone_colour(const RunPlotData& data, const std::string& name);

/// Semi-axes (metres) of the ellipse where a threat's probability is 1/2: its core.
Vec2 threat_core_half_axes_m(const Threat& threat, double horizontal_unit_m);

/// How far the threat field rises above the ground where it is drawn as a threat zone,
/// metres (negative outside). Eq. 12's maximum also lets the far tails of a strong field
/// poke out of deep valleys by a few metres; those are left out unless the strongest
/// threat there still has probability >= 0.05. `strongest` receives that threat.
double threat_zone_excess_m(const EquivalentDigitalMap& map, double x_m, double y_m, const Threat** strongest);

/// Buildings in the top view: pale when low, dark when tall; above an AMSL ceiling they
/// take the darkest shade (they must be flown around, not over).
RgbColour building_colour(double height_m, double tallest_m, const Ceiling& ceiling);
/// The ground is flat (an urban scene): the top view's colour bar shows building heights.
bool ground_is_flat(const SceneExtent& extent);

/// The entries every run figure's legend shows, only for what is present.
std::vector<LegendEntry> run_legend_entries(const EquivalentDigitalMap& map, const RunPlotData& data,
                                            bool with_profile_lines);

/// Font and line scale for a figure size (1 at 1200 x 800).
double ui_scale_for(FigureSize size);

/// The path the profile and ground track follow: flown, else the reference.
const std::vector<Vec3>& main_path(const RunPlotData& data);

}  // namespace uavplan::plot
