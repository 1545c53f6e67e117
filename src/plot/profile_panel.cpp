// The altitude profile: the path's altitude against what lies below it (ground, eq. 12
// height, the clearance floor h_min above it) and the ceiling, along the horizontal
// distance flown.
#include <algorithm>
#include <cmath>
#include <vector>

#include "figure_panels.hpp"
#include "figure_scene.hpp"
#include "markers.hpp"
#include "plot_frame.hpp"
#include "uavplan/plot/altitude_profile.hpp"

namespace uavplan::plot {

namespace {

std::vector<double> curve(const PlotFrame& frame, const std::vector<double>& s, const std::vector<double>& z) {
  std::vector<double> xy;
  xy.reserve(2 * s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    xy.push_back(frame.px(s[k]));
    xy.push_back(frame.py(z[k]));
  }
  return xy;
}

void fill_between(cairo_t* cr, const PlotFrame& frame, const std::vector<double>& s, const std::vector<double>& low,
                  const std::vector<double>& high, const RgbColour& colour) {
  if (s.empty()) return;
  cairo_new_path(cr);
  cairo_move_to(cr, frame.px(s[0]), frame.py(high[0]));
  for (std::size_t k = 1; k < s.size(); ++k) cairo_line_to(cr, frame.px(s[k]), frame.py(high[k]));
  for (std::size_t k = s.size(); k-- > 0;) cairo_line_to(cr, frame.px(s[k]), frame.py(low[k]));
  cairo_close_path(cr);
  set_colour(cr, colour);
  cairo_fill(cr);
}

}  // namespace

void draw_profile_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map, const RunPlotData& data,
                        double ui) {
  const std::vector<Vec3>& path = main_path(data);
  const double step = 0.5 * map.resolution_m();
  const AltitudeProfile p = sample_altitude_profile(map, path, step);
  const AltitudeProfile ref =
      data.flown.empty() ? AltitudeProfile{} : sample_altitude_profile(map, data.reference.points, step);
  std::vector<double> floor(p.size()), ceiling(p.size()), base(p.size());
  double low = std::numeric_limits<double>::infinity(), high = -low;
  const bool has_ceiling = data.ceiling.reference != Ceiling::Reference::None;
  for (std::size_t k = 0; k < p.size(); ++k) {
    floor[k] = p.equivalent_m[k] + data.min_clearance_m;
    ceiling[k] = data.ceiling.reference == Ceiling::Reference::AboveGround ? p.low_ground_m[k] + data.ceiling.value_m
                                                                           : data.ceiling.value_m;
    low = std::min(low, p.ground_m[k]);
    high = std::max({high, p.altitude_m[k], floor[k]});
    if (has_ceiling) high = std::max(high, ceiling[k]);
  }
  for (double z : ref.altitude_m) high = std::max(high, z);
  if (!std::isfinite(low)) {
    low = 0.0;
    high = 1.0;
  }
  low = std::min(0.0, low);
  const double headroom = 0.08 * (high - low);
  const double length =
      p.size() > 0 ? std::max(p.distance_m.back(), ref.size() > 0 ? ref.distance_m.back() : 0.0) : 1.0;
  const PixelRect inner{area.x + 75.0 * ui, area.y + 10.0 * ui, area.width - 90.0 * ui, area.height - 60.0 * ui};
  const PlotFrame frame(inner, {0.0, std::max(length, 1.0)}, {low, high + headroom});
  for (std::size_t k = 0; k < p.size(); ++k) base[k] = low;

  cairo_save(cr);
  frame.clip(cr);
  fill_between(cr, frame, p.distance_m, base, p.ground_m, {0.62, 0.50, 0.36});
  // What eq. 12 adds over the ground below the path: threat fields and buildings.
  fill_between(cr, frame, p.distance_m, p.ground_m, p.equivalent_m, FigurePalette::static_threat.with_alpha(0.45));
  stroke_with_halo(cr, curve(frame, p.distance_m, p.ground_m), {0.40, 0.30, 0.20}, 1.2 * ui, false);
  stroke_with_halo(cr, curve(frame, p.distance_m, floor), {0.35, 0.35, 0.35}, 1.4 * ui, true);
  if (has_ceiling) {
    stroke_with_halo(cr, curve(frame, p.distance_m, ceiling), FigurePalette::ceiling, 1.6 * ui, true);
  }
  for (const Vec3& r : data.replan_positions) {
    const double x = frame.px(distance_along_path_m(path, horizontal(r)));
    cairo_save(cr);
    set_colour(cr, FigurePalette::replan_event.shaded(0.7));
    cairo_set_line_width(cr, 1.2 * ui);
    const double dash[2] = {2.0 * ui, 3.0 * ui};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_move_to(cr, x, inner.y);
    cairo_line_to(cr, x, inner.bottom());
    cairo_stroke(cr);
    cairo_restore(cr);
    draw_marker(cr, x, frame.py(r.z()), MarkerShape::Diamond, 12.0 * ui, FigurePalette::replan_event);
  }
  if (ref.size() > 0) {
    stroke_with_halo(cr, curve(frame, ref.distance_m, ref.altitude_m), FigurePalette::reference, 1.8 * ui, true);
  }
  const RgbColour path_colour = data.flown.empty() ? FigurePalette::reference : FigurePalette::flown;
  stroke_with_halo(cr, curve(frame, p.distance_m, p.altitude_m), path_colour, 2.6 * ui, false);
  if (!data.waypoints.empty() && !data.flown.empty()) {
    for (const Vec3& w : data.waypoints) {
      draw_marker(cr, frame.px(distance_along_path_m(path, horizontal(w))), frame.py(w.z()), MarkerShape::Circle,
                  6.0 * ui, FigurePalette::flown);
    }
  }
  cairo_restore(cr);
  if (!path.empty()) {
    draw_marker(cr, frame.px(0.0), frame.py(path.front().z()), MarkerShape::Triangle, 14.0 * ui, {1.0, 1.0, 1.0});
    draw_marker(cr, frame.px(p.distance_m.back()), frame.py(path.back().z()), MarkerShape::Star, 18.0 * ui,
                {1.0, 0.85, 0.1});
  }
  frame.draw_axes(cr, "horizontal distance along the path (km)", "altitude above datum (m)", 1e-3, 1.0, ui, true);
}

}  // namespace uavplan::plot
