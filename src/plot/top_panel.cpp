// The top view: hill-shaded hypsometric raster, elevation contours by marching squares,
// threat zones (where their field rises above the ground, and their p = 1/2 core), no-fly
// zones, buildings and both paths.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "figure_panels.hpp"
#include "figure_scene.hpp"
#include "markers.hpp"
#include "plot_frame.hpp"
#include "uavplan/plot/axis_ticks.hpp"
#include "uavplan/plot/marching_squares.hpp"
#include "uavplan/plot/terrain_colour_map.hpp"

namespace uavplan::plot {

namespace {

/// The map resampled on a lattice of about `cells` nodes along the longer side.
HeightGrid resampled(const MapBounds& b, double resolution_m, int cells, const auto& value_at) {
  const double spacing = std::max(resolution_m, std::max(b.width_m(), b.depth_m()) / std::max(cells, 2));
  HeightGrid grid(b, spacing);
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    for (std::size_t i = 0; i < grid.columns(); ++i) { grid.at(i, j) = value_at(grid.node_x_m(i), grid.node_y_m(j)); }
  }
  return grid;
}

void paint_raster(cairo_t* cr, const PlotFrame& frame, const EquivalentDigitalMap& map, const RunPlotData& data,
                  const SceneExtent& extent) {
  const MapBounds& b = map.bounds();
  const int w = std::clamp(int(frame.area().width), 8, 900);
  const int h = std::clamp(int(frame.area().height), 8, 900);
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(image) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(image);
    return;
  }
  cairo_surface_flush(image);
  unsigned char* pixels = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const TerrainColourMap colours(extent.ground_low_m, extent.ground_high_m);
  const double px_x = b.width_m() / w, px_y = b.depth_m() / h;
  const Vec3 light = Vec3(-1.0, 1.0, 1.2).normalized();
  // Hill shading exaggerated so that relief reads at map scale.
  const double relief = std::max(
      1.0, 0.02 * std::max(b.width_m(), b.depth_m()) / std::max(extent.ground_high_m - extent.ground_low_m, 1.0));
  const HeightGrid& fused = map.fused_grid_everywhere();  // shaded over the whole map
  for (int r = 0; r < h; ++r) {
    const double y = b.y_max_m - (r + 0.5) * px_y;
    auto* row = reinterpret_cast<std::uint32_t*>(pixels + std::ptrdiff_t(r) * stride);
    for (int c = 0; c < w; ++c) {
      const double x = b.x_min_m + (c + 0.5) * px_x;
      const double ground = map.ground_height_m(x, y);
      const double e = 0.75 * std::max(px_x, map.resolution_m());
      const double gx = (fused.bilinear(x + e, y) - fused.bilinear(x - e, y)) / (2 * e);
      const double gy = (fused.bilinear(x, y + e) - fused.bilinear(x, y - e)) / (2 * e);
      const Vec3 normal = Vec3(-relief * gx, -relief * gy, 1.0).normalized();
      const double shade = std::clamp(0.55 + 0.55 * normal.dot(light), 0.3, 1.1);
      RgbColour colour = colours.at(ground);
      const Threat* top = nullptr;
      const double excess = threat_zone_excess_m(map, x, y, &top);
      if (top != nullptr && excess > 0.0) {
        colour = colour.mixed_with(threat_colour(data, top->name), std::clamp(0.4 + excess / 500.0, 0.4, 0.8));
      }
      colour = colour.shaded(shade);
      auto channel = [](double v) { return std::uint32_t(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5); };
      row[c] = (channel(colour.r) << 16) | (channel(colour.g) << 8) | channel(colour.b);
    }
  }
  cairo_surface_mark_dirty(image);
  cairo_save(cr);
  cairo_translate(cr, frame.area().x, frame.area().y);
  cairo_scale(cr, frame.area().width / w, frame.area().height / h);
  cairo_set_source_surface(cr, image, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(image);
}

void stroke_segments(cairo_t* cr, const PlotFrame& frame, const std::vector<ContourSegment>& segs) {
  for (const auto& s : segs) {
    cairo_move_to(cr, frame.px(s.a.x()), frame.py(s.a.y()));
    cairo_line_to(cr, frame.px(s.b.x()), frame.py(s.b.y()));
  }
  cairo_stroke(cr);
}

/// Iso-lines need no more detail than a node every 3 pixels of the frame.
int contour_cells(const PlotFrame& frame) {
  return std::clamp(int(std::max(frame.area().width, frame.area().height) / 3.0), 20, 250);
}

void draw_contours(cairo_t* cr, const PlotFrame& frame, const EquivalentDigitalMap& map, const SceneExtent& extent,
                   double ui) {
  const HeightGrid ground = resampled(map.bounds(), map.resolution_m(), contour_cells(frame),
                                      [&](double x, double y) { return map.ground_height_m(x, y); });
  const double step = nice_tick_step(extent.ground_low_m, extent.ground_high_m, 12);
  cairo_save(cr);
  for (double level : nice_ticks(extent.ground_low_m, extent.ground_high_m, 12)) {
    const bool index_line = std::fmod(std::abs(level), 5.0 * step) < 1e-6 * step;
    cairo_set_source_rgba(cr, 0.25, 0.16, 0.08, index_line ? 0.75 : 0.45);
    cairo_set_line_width(cr, (index_line ? 1.2 : 0.6) * ui);
    stroke_segments(cr, frame, contour_segments(ground, level));
  }
  cairo_restore(cr);
}

void draw_threats(cairo_t* cr, const PlotFrame& frame, const EquivalentDigitalMap& map, const RunPlotData& data,
                  double ui) {
  const double unit = map.spec().horizontal_unit_m;
  for (const Threat& t : map.spec().threats) {
    const RgbColour colour = threat_colour(data, t.name);
    // Outline of where this threat dominates eq. 12 (the zone planners must avoid).
    const HeightGrid excess =
        resampled(map.bounds(), map.resolution_m(), contour_cells(frame), [&](double x, double y) {
          const Threat* top = nullptr;
          const double e = threat_zone_excess_m(map, x, y, &top);
          return top == &t ? e : -1.0;
        });
    cairo_save(cr);
    set_colour(cr, colour.shaded(0.7));
    cairo_set_line_width(cr, 1.6 * ui);
    stroke_segments(cr, frame, contour_segments(excess, 0.0));
    // Its core, p = 1/2, dashed.
    const Vec2 half = threat_core_half_axes_m(t, unit);
    cairo_new_path(cr);
    for (int k = 0; k <= 72; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 72.0;
      const double x = frame.px(t.x_m + half.x() * std::cos(a));
      const double y = frame.py(t.y_m + half.y() * std::sin(a));
      if (k == 0)
        cairo_move_to(cr, x, y);
      else
        cairo_line_to(cr, x, y);
    }
    const double dash[2] = {5.0 * ui, 3.0 * ui};
    cairo_set_dash(cr, dash, 2, 0.0);
    set_colour(cr, colour);
    cairo_set_line_width(cr, 1.6 * ui);
    cairo_stroke(cr);
    cairo_restore(cr);
    const double cx = frame.px(t.x_m), cy = frame.py(t.y_m);
    draw_marker(cr, cx, cy, MarkerShape::Circle, 5.0 * ui, colour);
    draw_text(cr, cx + 5.0 * ui, cy - 3.0 * ui,
              t.name.empty() ? (is_pop_up(data, t.name) ? "pop-up threat" : "threat") : t.name,
              {.size_px = 10.5 * ui, .colour = colour.shaded(0.55), .align_y = 1.0});
  }
}

void zone_path(cairo_t* cr, const PlotFrame& frame, const NoFlyZone& z) {
  cairo_new_path(cr);
  if (z.shape == NoFlyZone::Shape::Circle) {
    const double rx = frame.px(z.centre.x() + z.radius_m) - frame.px(z.centre.x());
    cairo_arc(cr, frame.px(z.centre.x()), frame.py(z.centre.y()), rx, 0.0, 2.0 * std::numbers::pi);
  } else {
    for (std::size_t k = 0; k < z.polygon.size(); ++k) {
      const double x = frame.px(z.polygon[k].x()), y = frame.py(z.polygon[k].y());
      if (k == 0)
        cairo_move_to(cr, x, y);
      else
        cairo_line_to(cr, x, y);
    }
  }
  cairo_close_path(cr);
}

void draw_zones_and_buildings(cairo_t* cr, const PlotFrame& frame, const EquivalentDigitalMap& map,
                              const RunPlotData& data, double ui) {
  cairo_save(cr);
  double tallest = 0.0;
  for (const Building& bd : map.spec().buildings) tallest = std::max(tallest, bd.height_m);
  for (const Building& bd : map.spec().buildings) {
    if (bd.footprint.size() < 3) continue;
    cairo_new_path(cr);
    for (std::size_t k = 0; k < bd.footprint.size(); ++k) {
      const double x = frame.px(bd.footprint[k].x()), y = frame.py(bd.footprint[k].y());
      if (k == 0)
        cairo_move_to(cr, x, y);
      else
        cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
    set_colour(cr, building_colour(bd.height_m, tallest, data.ceiling));
    cairo_fill_preserve(cr);
    set_colour(cr, FigurePalette::ink.with_alpha(0.8));
    cairo_set_line_width(cr, 0.8 * ui);
    cairo_stroke(cr);
  }
  for (const NoFlyZone& z : map.spec().no_fly_zones) {
    const RgbColour colour = zone_colour(data, z.name);
    zone_path(cr, frame, z);
    set_colour(cr, colour.with_alpha(0.25));
    cairo_fill_preserve(cr);
    set_colour(cr, colour);
    cairo_set_line_width(cr, 2.0 * ui);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

std::vector<double> frame_points(const PlotFrame& frame, const std::vector<Vec3>& path) {
  std::vector<double> xy;
  for (const Vec3& p : path) {
    xy.push_back(frame.px(p.x()));
    xy.push_back(frame.py(p.y()));
  }
  return xy;
}

double draw_colour_bar(cairo_t* cr, double x, const PixelRect& frame_area, double low, double high,
                       const std::function<RgbColour(double)>& colour_at, const std::string& label, double ui) {
  const double w = 14.0 * ui;
  const double top = frame_area.y + 0.1 * frame_area.height;
  const double h = 0.8 * frame_area.height;
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, top + h, 0.0, top);
  for (int k = 0; k <= 20; ++k) {
    const double t = k / 20.0;
    const RgbColour c = colour_at(low + t * (high - low));
    cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
  }
  cairo_save(cr);
  cairo_rectangle(cr, x, top, w, h);
  cairo_set_source(cr, gradient);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(gradient);
  set_colour(cr, FigurePalette::ink);
  cairo_set_line_width(cr, 1.0 * ui);
  cairo_stroke(cr);
  const double step = nice_tick_step(low, high, 6);
  double widest = 0.0;
  for (double v : nice_ticks(low, high, 6)) {
    const double y = top + h - (v - low) / (high - low) * h;
    cairo_move_to(cr, x + w, y);
    cairo_line_to(cr, x + w + 4.0 * ui, y);
    cairo_stroke(cr);
    const TextStyle style{.size_px = 10.5 * ui, .align_y = 0.5};
    widest = std::max(widest, text_width(cr, format_tick(v, step), style));
    draw_text(cr, x + w + 6.0 * ui, y, format_tick(v, step), style);
  }
  draw_text(cr, x + w + 8.0 * ui + widest, top + 0.5 * h, label,
            {.size_px = 12.0 * ui, .align_x = 0.5, .align_y = 1.0, .angle_rad = -0.5 * std::numbers::pi});
  cairo_restore(cr);
  return x + w + 30.0 * ui + widest;
}

}  // namespace

double draw_top_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map, const RunPlotData& data,
                      double ui, bool colour_bar) {
  const SceneExtent extent = scene_extent(map, data);
  const MapBounds& b = map.bounds();
  const double bar = colour_bar ? 75.0 * ui : 0.0;
  const PixelRect inner{area.x + 65.0 * ui, area.y + 8.0 * ui, area.width - 80.0 * ui - bar, area.height - 55.0 * ui};
  const PlotFrame frame = PlotFrame::with_equal_aspect(inner, {b.x_min_m, b.x_max_m}, {b.y_min_m, b.y_max_m});
  cairo_save(cr);
  frame.clip(cr);
  paint_raster(cr, frame, map, data, extent);
  draw_contours(cr, frame, map, extent, ui);
  draw_zones_and_buildings(cr, frame, map, data, ui);
  draw_threats(cr, frame, map, data, ui);
  // As in the 3D view: flown wide underneath, reference thin on top.
  stroke_with_halo(cr, frame_points(frame, data.flown.points), FigurePalette::flown, 4.4 * ui, false);
  stroke_with_halo(cr, frame_points(frame, data.reference.points), FigurePalette::reference,
                   data.flown.empty() ? 2.6 * ui : 1.8 * ui, false, data.flown.empty());
  for (const Vec3& w : data.waypoints) {
    draw_marker(cr, frame.px(w.x()), frame.py(w.y()), MarkerShape::Circle, 6.0 * ui, FigurePalette::flown);
  }
  for (const Vec3& r : data.replan_positions) {
    draw_marker(cr, frame.px(r.x()), frame.py(r.y()), MarkerShape::Diamond, 13.0 * ui, FigurePalette::replan_event);
  }
  draw_marker(cr, frame.px(data.start.x()), frame.py(data.start.y()), MarkerShape::Triangle, 16.0 * ui,
              {1.0, 1.0, 1.0});
  draw_marker(cr, frame.px(data.goal.x()), frame.py(data.goal.y()), MarkerShape::Star, 20.0 * ui, {1.0, 0.85, 0.1});
  cairo_restore(cr);
  frame.draw_axes(cr, "x east (km)", "y north (km)", 1e-3, 1e-3, ui, false);
  if (!colour_bar) return frame.area().right();
  const double bar_x = frame.area().right() + 14.0 * ui;
  if (ground_is_flat(extent) && !map.spec().buildings.empty()) {
    double tallest = 0.0;
    for (const Building& bd : map.spec().buildings) tallest = std::max(tallest, bd.height_m);
    return draw_colour_bar(
        cr, bar_x, frame.area(), 0.0, std::max(tallest, 1.0), [&](double h) { return building_colour(h, tallest, {}); },
        "building height (m)", ui);
  }
  const TerrainColourMap colours(extent.ground_low_m, extent.ground_high_m);
  return draw_colour_bar(
      cr, bar_x, frame.area(), extent.ground_low_m, extent.ground_high_m, [&](double h) { return colours.at(h); },
      "ground height (m)", ui);
}

}  // namespace uavplan::plot
