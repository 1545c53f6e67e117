#include "markers.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "canvas_text.hpp"

namespace uavplan::plot {

void draw_marker(cairo_t* cr, double x, double y, MarkerShape shape, double size, const RgbColour& fill) {
  const double r = 0.5 * size;
  cairo_save(cr);
  cairo_new_path(cr);
  switch (shape) {
    case MarkerShape::Circle: cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi); break;
    case MarkerShape::Square: cairo_rectangle(cr, x - r, y - r, size, size); break;
    case MarkerShape::Diamond:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + r);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      break;
    case MarkerShape::Triangle:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + 0.87 * r, y + 0.5 * r);
      cairo_line_to(cr, x - 0.87 * r, y + 0.5 * r);
      cairo_close_path(cr);
      break;
    case MarkerShape::Star:
      for (int k = 0; k < 10; ++k) {
        const double a = -0.5 * std::numbers::pi + k * std::numbers::pi / 5.0;
        const double rr = (k % 2 == 0) ? r : 0.45 * r;
        if (k == 0) {
          cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        } else {
          cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        }
      }
      cairo_close_path(cr);
      break;
  }
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, std::max(1.0, 0.12 * size));
  set_colour(cr, FigurePalette::ink);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void stroke_with_halo(cairo_t* cr, std::span<const double> xy, const RgbColour& colour, double width, bool dashed,
                      bool halo) {
  if (xy.size() < 4) return;
  // Thinner than this, anti-aliasing washes the colour out at small figure sizes.
  width = std::max(width, 1.3);
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  auto trace = [&] {
    cairo_new_path(cr);
    cairo_move_to(cr, xy[0], xy[1]);
    for (std::size_t k = 2; k + 1 < xy.size(); k += 2) cairo_line_to(cr, xy[k], xy[k + 1]);
  };
  if (halo) {
    trace();
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, width + 3.0);
    cairo_stroke(cr);
  }
  trace();
  if (dashed) {
    const double dash[2] = {3.0 * width, 2.0 * width};
    cairo_set_dash(cr, dash, 2, 0.0);
  }
  set_colour(cr, colour);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
  cairo_restore(cr);
}

}  // namespace uavplan::plot
