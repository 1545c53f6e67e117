#include "legend.hpp"

#include <algorithm>

#include "canvas_text.hpp"

namespace uavplan::plot {

double legend_width(cairo_t* cr, std::span<const LegendEntry> entries, double ui_scale) {
  const TextStyle style{.size_px = 12.0 * ui_scale};
  double widest = 0.0;
  for (const auto& e : entries) widest = std::max(widest, text_width(cr, e.label, style));
  return 8.0 * ui_scale + 26.0 * ui_scale + 6.0 * ui_scale + widest + 8.0 * ui_scale;
}

double draw_legend(cairo_t* cr, double x, double y, std::span<const LegendEntry> entries, double ui_scale) {
  if (entries.empty()) return 0.0;
  const TextStyle style{.size_px = 12.0 * ui_scale, .align_y = 0.5};
  const double row = 20.0 * ui_scale;
  const double swatch = 26.0 * ui_scale;
  const double pad = 8.0 * ui_scale;
  double widest = 0.0;
  for (const auto& e : entries) widest = std::max(widest, text_width(cr, e.label, style));
  const double width = pad + swatch + 6.0 * ui_scale + widest + pad;
  const double height = 2.0 * pad + row * double(entries.size());
  cairo_save(cr);
  cairo_rectangle(cr, x, y, width, height);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  double cy = y + pad + 0.5 * row;
  for (const auto& e : entries) {
    const double sx = x + pad;
    switch (e.kind) {
      case LegendEntry::Kind::Line:
      case LegendEntry::Kind::DashedLine: {
        const double xy[4] = {sx, cy, sx + swatch, cy};
        stroke_with_halo(cr, xy, e.colour, 2.5 * ui_scale, e.kind == LegendEntry::Kind::DashedLine);
        break;
      }
      case LegendEntry::Kind::Patch:
        cairo_rectangle(cr, sx, cy - 0.3 * row, swatch, 0.6 * row);
        set_colour(cr, e.colour);
        cairo_fill_preserve(cr);
        set_colour(cr, e.colour.shaded(0.6).with_alpha(1.0));
        cairo_set_line_width(cr, 1.0 * ui_scale);
        cairo_stroke(cr);
        break;
      case LegendEntry::Kind::Marker:
        draw_marker(cr, sx + 0.5 * swatch, cy, e.marker, 11.0 * ui_scale, e.colour);
        break;
    }
    draw_text(cr, sx + swatch + 6.0 * ui_scale, cy, e.label, style);
    cy += row;
  }
  cairo_restore(cr);
  return height;
}

}  // namespace uavplan::plot
