#pragma once
#include <cairo.h>

#include "canvas_text.hpp"
#include "uavplan/map/equivalent_digital_map.hpp"
#include "uavplan/plot/figure_format.hpp"
#include "uavplan/plot/perspective_camera.hpp"
#include "uavplan/plot/run_figures.hpp"

namespace uavplan::plot {

/// The three views, each drawn inside a rectangle of a figure so a figure can hold one
/// or several (the comparison). Titles and legends are the figure's, not the panel's.
/// `vector_output` lowers the terrain mesh density so SVG files stay small.
/// Returns the vertical exaggeration it used.
double draw_perspective_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map,
                              const RunPlotData& data, bool vector_output, double ui_scale,
                              const CameraSetup& camera = {});
/// Returns the right edge of what it drew (the colour bar, when asked for).
double draw_top_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map, const RunPlotData& data,
                      double ui_scale, bool colour_bar);
void draw_profile_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map, const RunPlotData& data,
                        double ui_scale);

}  // namespace uavplan::plot
