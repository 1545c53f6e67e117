#pragma once
#include <cairo.h>

#include <span>
#include <string>

#include "markers.hpp"
#include "uavplan/plot/rgb_colour.hpp"

namespace uavplan::plot {

struct LegendEntry {
  enum class Kind { Line, DashedLine, Patch, Marker };
  Kind kind = Kind::Line;
  RgbColour colour;
  std::string label;
  MarkerShape marker = MarkerShape::Circle;
};

/// Draws a boxed legend with its top-left corner at (x, y), entries one per row; returns
/// its height.
double legend_width(cairo_t* cr, std::span<const LegendEntry> entries, double ui_scale);
double draw_legend(cairo_t* cr, double x, double y, std::span<const LegendEntry> entries, double ui_scale);

}  // namespace uavplan::plot
