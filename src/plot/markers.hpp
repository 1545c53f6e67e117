#pragma once
#include <cairo.h>

#include <span>

#include "uavplan/plot/rgb_colour.hpp"

namespace uavplan::plot {

enum class MarkerShape { Circle, Triangle, Star, Diamond, Square };

/// A filled marker with a dark outline, centred on (x, y); size is its diameter.
void draw_marker(cairo_t* cr, double x, double y, MarkerShape shape, double size, const RgbColour& fill);

/// A polyline of pixel points (x0, y0, x1, y1, ...) with a white halo under it, so it
/// stays readable over any terrain colour.
/// halo = false draws the bare line (a line on top of another one).
void stroke_with_halo(cairo_t* cr, std::span<const double> xy, const RgbColour& colour, double width, bool dashed,
                      bool halo = true);

}  // namespace uavplan::plot
