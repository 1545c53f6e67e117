#pragma once
#include <cairo.h>

#include <string_view>

#include "uavplan/plot/rgb_colour.hpp"

namespace uavplan::plot {

/// A rectangle on the figure, pixels, y down.
struct PixelRect {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;

  double right() const noexcept { return x + width; }
  double bottom() const noexcept { return y + height; }
};

struct TextStyle {
  double size_px = 13.0;
  bool bold = false;
  RgbColour colour = FigurePalette::ink;
  /// 0 left, 0.5 centre, 1 right of the anchor.
  double align_x = 0.0;
  /// 0 top, 0.5 middle, 1 bottom of the anchor.
  double align_y = 0.0;
  /// Counter-clockwise rotation about the anchor, radians.
  double angle_rad = 0.0;
};

void set_colour(cairo_t* cr, const RgbColour& c);
void draw_text(cairo_t* cr, double x, double y, std::string_view text, const TextStyle& style);
/// Width of the text in pixels at that style.
double text_width(cairo_t* cr, std::string_view text, const TextStyle& style);

/// Title in bold centred over the top of the figure, subtitle below it in grey.
void draw_figure_title(cairo_t* cr, double figure_width, double scale, std::string_view title,
                       std::string_view subtitle);

}  // namespace uavplan::plot
