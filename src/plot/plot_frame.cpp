#include "plot_frame.hpp"

#include <algorithm>

#include "uavplan/plot/axis_ticks.hpp"

namespace uavplan::plot {

PlotFrame::PlotFrame(const PixelRect& area, AxisRange x, AxisRange y) : area_(area), x_(x), y_(y) {
  if (!(x_.high > x_.low)) x_.high = x_.low + 1.0;
  if (!(y_.high > y_.low)) y_.high = y_.low + 1.0;
}

PlotFrame PlotFrame::with_equal_aspect(const PixelRect& area, AxisRange x, AxisRange y) {
  const double sx = area.width / std::max(x.high - x.low, 1e-12);
  const double sy = area.height / std::max(y.high - y.low, 1e-12);
  const double s = std::min(sx, sy);
  const double w = s * (x.high - x.low);
  const double h = s * (y.high - y.low);
  return {{area.x + 0.5 * (area.width - w), area.y + 0.5 * (area.height - h), w, h}, x, y};
}

double PlotFrame::px(double x) const noexcept { return area_.x + (x - x_.low) / (x_.high - x_.low) * area_.width; }

double PlotFrame::py(double y) const noexcept {
  return area_.bottom() - (y - y_.low) / (y_.high - y_.low) * area_.height;
}

void PlotFrame::clip(cairo_t* cr) const {
  cairo_rectangle(cr, area_.x, area_.y, area_.width, area_.height);
  cairo_clip(cr);
}

void PlotFrame::draw_axes(cairo_t* cr, const std::string& x_label, const std::string& y_label, double x_label_scale,
                          double y_label_scale, double ui_scale, bool grid) const {
  const double tick = 5.0 * ui_scale;
  const TextStyle tick_style{.size_px = 11.0 * ui_scale};
  const auto x_ticks = nice_ticks(x_.low * x_label_scale, x_.high * x_label_scale, 8);
  const auto y_ticks = nice_ticks(y_.low * y_label_scale, y_.high * y_label_scale, 6);
  const double x_step = nice_tick_step(x_.low * x_label_scale, x_.high * x_label_scale, 8);
  const double y_step = nice_tick_step(y_.low * y_label_scale, y_.high * y_label_scale, 6);
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0 * ui_scale);
  if (grid) {
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.10);
    for (double v : x_ticks) {
      cairo_move_to(cr, px(v / x_label_scale), area_.y);
      cairo_line_to(cr, px(v / x_label_scale), area_.bottom());
    }
    for (double v : y_ticks) {
      cairo_move_to(cr, area_.x, py(v / y_label_scale));
      cairo_line_to(cr, area_.right(), py(v / y_label_scale));
    }
    cairo_stroke(cr);
  }
  set_colour(cr, FigurePalette::ink);
  cairo_rectangle(cr, area_.x, area_.y, area_.width, area_.height);
  cairo_stroke(cr);
  for (double v : x_ticks) {
    const double x = px(v / x_label_scale);
    cairo_move_to(cr, x, area_.bottom());
    cairo_line_to(cr, x, area_.bottom() + tick);
    cairo_stroke(cr);
    TextStyle s = tick_style;
    s.align_x = 0.5;
    draw_text(cr, x, area_.bottom() + tick + 2.0 * ui_scale, format_tick(v, x_step), s);
  }
  double widest = 0.0;
  for (double v : y_ticks) {
    const double y = py(v / y_label_scale);
    cairo_move_to(cr, area_.x - tick, y);
    cairo_line_to(cr, area_.x, y);
    cairo_stroke(cr);
    TextStyle s = tick_style;
    s.align_x = 1.0;
    s.align_y = 0.5;
    const std::string label = format_tick(v, y_step);
    widest = std::max(widest, text_width(cr, label, s));
    draw_text(cr, area_.x - tick - 3.0 * ui_scale, y, label, s);
  }
  const TextStyle label_style{.size_px = 13.0 * ui_scale, .align_x = 0.5};
  draw_text(cr, area_.x + 0.5 * area_.width, area_.bottom() + tick + 18.0 * ui_scale, x_label, label_style);
  TextStyle vertical = label_style;
  vertical.angle_rad = 1.5707963267948966;
  vertical.align_y = 1.0;
  draw_text(cr, area_.x - tick - widest - 8.0 * ui_scale, area_.y + 0.5 * area_.height, y_label, vertical);
  cairo_restore(cr);
}

}  // namespace uavplan::plot
