#pragma once
#include <cairo.h>

#include <string>

#include "canvas_text.hpp"

namespace uavplan::plot {

/// Data range of one axis.
struct AxisRange {
  double low = 0.0;
  double high = 1.0;
};

/// A 2D plot area: maps data coordinates onto a pixel rectangle (y up) and draws the
/// frame, ticks, tick labels, grid and axis labels around it.
class PlotFrame {
 public:
  PlotFrame(const PixelRect& area, AxisRange x, AxisRange y);
  /// Shrinks `area` (keeping it centred) so one data unit is as long on both axes.
  static PlotFrame with_equal_aspect(const PixelRect& area, AxisRange x, AxisRange y);

  double px(double x) const noexcept;
  double py(double y) const noexcept;
  const PixelRect& area() const noexcept { return area_; }
  const AxisRange& x_range() const noexcept { return x_; }
  const AxisRange& y_range() const noexcept { return y_; }

  /// Ticks show value * label_scale (e.g. 0.001 to label metres as km).
  void draw_axes(cairo_t* cr, const std::string& x_label, const std::string& y_label, double x_label_scale,
                 double y_label_scale, double ui_scale, bool grid) const;
  void clip(cairo_t* cr) const;

 private:
  PixelRect area_;
  AxisRange x_;
  AxisRange y_;
};

}  // namespace uavplan::plot
