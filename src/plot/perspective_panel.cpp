// The 3D view: the equivalent digital map as a shaded mesh, drawn back to front together
// with building prisms and no-fly-zone walls (painter's algorithm), then the paths on top.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "figure_panels.hpp"
#include "figure_scene.hpp"
#include "markers.hpp"
#include "uavplan/plot/axis_ticks.hpp"
#include "uavplan/plot/terrain_colour_map.hpp"

namespace uavplan::plot {

namespace {

struct Face {
  std::vector<ScreenPoint> points;
  RgbColour fill;
  double depth = 0.0;
  /// Opaque faces are also stroked in their own colour to hide anti-aliasing seams.
  bool seal_seams = true;
};

const Vec3 light_direction = Vec3(-1.0, 1.0, 1.6).normalized();

double lambert(const Vec3& normal) {
  return std::clamp(0.40 + 0.70 * std::max(0.0, normal.dot(light_direction)), 0.0, 1.05);
}

RgbColour clamped(const RgbColour& c) { return {std::min(c.r, 1.0), std::min(c.g, 1.0), std::min(c.b, 1.0), c.alpha}; }

double mean_depth(const std::vector<ScreenPoint>& points) {
  double d = 0.0;
  for (const auto& p : points) d += p.depth;
  return d / double(points.size());
}

class SceneFaces {
 public:
  SceneFaces(const EquivalentDigitalMap& map, const RunPlotData& data, const PerspectiveCamera& camera,
             const SceneExtent& extent)
      : map_(map), data_(data), camera_(camera), extent_(extent), colours_(extent.ground_low_m, extent.ground_high_m) {}

  void add_terrain(int cells_long_side);
  void add_buildings();
  void add_no_fly_zones();
  void draw(cairo_t* cr);

 private:
  void add(std::vector<ScreenPoint> pts, const RgbColour& fill, bool seal) {
    const double depth = mean_depth(pts);
    faces_.push_back({std::move(pts), fill, depth, seal});
  }
  RgbColour cell_colour(double x, double y) const;

  const EquivalentDigitalMap& map_;
  const RunPlotData& data_;
  const PerspectiveCamera& camera_;
  SceneExtent extent_;
  TerrainColourMap colours_;
  std::vector<Face> faces_;
};

RgbColour SceneFaces::cell_colour(double x, double y) const {
  RgbColour c = colours_.at(map_.ground_height_m(x, y));
  const Threat* top = nullptr;
  const double excess = threat_zone_excess_m(map_, x, y, &top);
  if (top != nullptr && excess > 0.0) {
    c = c.mixed_with(threat_colour(data_, top->name), std::clamp(0.45 + excess / 400.0, 0.45, 0.85));
  }
  return c;
}

void SceneFaces::add_terrain(int cells_long_side) {
  const MapBounds& b = map_.bounds();
  const double longer = std::max(b.width_m(), b.depth_m());
  const HeightGrid& fused = map_.fused_grid_everywhere();
  const int max_x = std::max(1, int(fused.columns()) - 1);
  const int max_y = std::max(1, int(fused.rows()) - 1);
  const int nx = std::clamp(int(std::lround(cells_long_side * b.width_m() / longer)), 2, max_x);
  const int ny = std::clamp(int(std::lround(cells_long_side * b.depth_m() / longer)), 2, max_y);
  const double dx = b.width_m() / nx, dy = b.depth_m() / ny;
  std::vector<Vec3> world((nx + 1) * (ny + 1));
  std::vector<ScreenPoint> screen(world.size());
  auto index = [nx](int i, int j) { return std::size_t(j) * std::size_t(nx + 1) + std::size_t(i); };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = b.x_min_m + i * dx, y = b.y_min_m + j * dy;
      world[index(i, j)] = Vec3(x, y, fused.bilinear(x, y));
      screen[index(i, j)] = camera_.project(world[index(i, j)]);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Vec3 v00 = camera_.to_view_frame(world[index(i, j)]);
      const Vec3 a = camera_.to_view_frame(world[index(i + 1, j)]) - v00;
      const Vec3 c = camera_.to_view_frame(world[index(i, j + 1)]) - v00;
      const Vec3 normal = a.cross(c).normalized();
      const RgbColour base = cell_colour(b.x_min_m + (i + 0.5) * dx, b.y_min_m + (j + 0.5) * dy);
      add({screen[index(i, j)], screen[index(i + 1, j)], screen[index(i + 1, j + 1)], screen[index(i, j + 1)]},
          clamped(base.shaded(lambert(normal))), true);
    }
  }
  // Skirts down to the base make the map read as a solid block.
  const RgbColour earth{0.50, 0.42, 0.33};
  auto skirt = [&](int i0, int j0, int i1, int j1, double light) {
    const Vec3& p = world[index(i0, j0)];
    const Vec3& q = world[index(i1, j1)];
    add({camera_.project(p), camera_.project(q), camera_.project({q.x(), q.y(), extent_.z_low_m}),
         camera_.project({p.x(), p.y(), extent_.z_low_m})},
        earth.shaded(light), true);
  };
  for (int i = 0; i < nx; ++i) {
    skirt(i, 0, i + 1, 0, 0.95);
    skirt(i, ny, i + 1, ny, 0.70);
  }
  for (int j = 0; j < ny; ++j) {
    skirt(0, j, 0, j + 1, 0.80);
    skirt(nx, j, nx, j + 1, 0.60);
  }
}

void SceneFaces::add_buildings() {
  for (const Building& bd : map_.spec().buildings) {
    const auto& fp = bd.footprint;
    if (fp.size() < 3) continue;
    double area2 = 0.0, base = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < fp.size(); ++k) {
      const Vec2& p = fp[k];
      const Vec2& q = fp[(k + 1) % fp.size()];
      area2 += p.x() * q.y() - q.x() * p.y();
      base = std::min(base, map_.ground_height_m(p.x(), p.y()));
    }
    const double orientation = area2 >= 0.0 ? 1.0 : -1.0;
    std::vector<ScreenPoint> roof;
    for (std::size_t k = 0; k < fp.size(); ++k) {
      const Vec2& p = fp[k];
      const Vec2& q = fp[(k + 1) % fp.size()];
      roof.push_back(camera_.project({p.x(), p.y(), bd.height_m}));
      const Vec2 edge = q - p;
      const Vec3 outward = Vec3(edge.y(), -edge.x(), 0.0).normalized() * orientation;
      const Vec3 centre =
          camera_.to_view_frame({0.5 * (p.x() + q.x()), 0.5 * (p.y() + q.y()), 0.5 * (base + bd.height_m)});
      if (outward.dot(centre - camera_.eye()) >= 0.0) continue;  // faces away
      add({camera_.project({p.x(), p.y(), base}), camera_.project({q.x(), q.y(), base}),
           camera_.project({q.x(), q.y(), bd.height_m}), camera_.project({p.x(), p.y(), bd.height_m})},
          clamped(FigurePalette::building.shaded(0.45 + 0.6 * lambert(outward))), true);
    }
    add(std::move(roof), clamped(FigurePalette::building.shaded(1.25)), true);
  }
}

void SceneFaces::add_no_fly_zones() {
  for (const NoFlyZone& z : map_.spec().no_fly_zones) {
    std::vector<Vec2> ring;
    if (z.shape == NoFlyZone::Shape::Circle) {
      for (int k = 0; k < 48; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 48.0;
        ring.push_back(z.centre + z.radius_m * Vec2(std::cos(a), std::sin(a)));
      }
    } else {
      ring = z.polygon;
    }
    if (ring.size() < 3) continue;
    const double top = std::min(z.ceiling_m, extent_.z_high_m);
    const RgbColour colour = zone_colour(data_, z.name);
    std::vector<ScreenPoint> cap;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Vec2& p = ring[k];
      const Vec2& q = ring[(k + 1) % ring.size()];
      const double bp = std::max(z.floor_m, map_.ground_height_m(p.x(), p.y()));
      const double bq = std::max(z.floor_m, map_.ground_height_m(q.x(), q.y()));
      add({camera_.project({p.x(), p.y(), bp}), camera_.project({q.x(), q.y(), bq}),
           camera_.project({q.x(), q.y(), top}), camera_.project({p.x(), p.y(), top})},
          colour.with_alpha(0.22), false);
      cap.push_back(camera_.project({p.x(), p.y(), top}));
    }
    add(std::move(cap), colour.with_alpha(0.12), false);
  }
}

void SceneFaces::draw(cairo_t* cr) {
  std::sort(faces_.begin(), faces_.end(), [](const Face& a, const Face& b) { return a.depth > b.depth; });
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_width(cr, 0.6);
  for (const Face& f : faces_) {
    cairo_new_path(cr);
    cairo_move_to(cr, f.points[0].x, f.points[0].y);
    for (std::size_t k = 1; k < f.points.size(); ++k) cairo_line_to(cr, f.points[k].x, f.points[k].y);
    cairo_close_path(cr);
    set_colour(cr, f.fill);
    if (f.seal_seams) {
      cairo_fill_preserve(cr);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
}

std::vector<double> projected(const PerspectiveCamera& camera, const std::vector<Vec3>& path) {
  std::vector<double> xy;
  xy.reserve(2 * path.size());
  for (const Vec3& p : path) {
    const ScreenPoint s = camera.project(p);
    xy.push_back(s.x);
    xy.push_back(s.y);
  }
  return xy;
}

/// The path's shadow on the equivalent surface, so its horizontal route reads in 3D.
std::vector<double> ground_track(const PerspectiveCamera& camera, const EquivalentDigitalMap& map,
                                 const std::vector<Vec3>& path) {
  std::vector<double> xy;
  const double step = 2.0 * map.resolution_m();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec3& a = path[k];
    const Vec3& b = path[k + 1];
    const int pieces = std::max(1, int(std::ceil((horizontal(b) - horizontal(a)).norm() / step)));
    for (int m = (k == 0 ? 0 : 1); m <= pieces; ++m) {
      const Vec3 p = a + (double(m) / pieces) * (b - a);
      const ScreenPoint s = camera.project({p.x(), p.y(), map.obstacle_height_m(p.x(), p.y())});
      xy.push_back(s.x);
      xy.push_back(s.y);
    }
  }
  return xy;
}

void drop_line(cairo_t* cr, const PerspectiveCamera& camera, const EquivalentDigitalMap& map, const Vec3& p,
               double ui) {
  const ScreenPoint top = camera.project(p);
  const ScreenPoint foot = camera.project({p.x(), p.y(), map.obstacle_height_m(p.x(), p.y())});
  cairo_save(cr);
  cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.7);
  cairo_set_line_width(cr, 1.2 * ui);
  const double dash[2] = {3.0 * ui, 2.0 * ui};
  cairo_set_dash(cr, dash, 2, 0.0);
  cairo_move_to(cr, foot.x, foot.y);
  cairo_line_to(cr, top.x, top.y);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_threat_cores(cairo_t* cr, const PerspectiveCamera& camera, const EquivalentDigitalMap& map,
                       const RunPlotData& data, double ui) {
  for (const Threat& t : map.spec().threats) {
    const Vec2 half = threat_core_half_axes_m(t, map.spec().horizontal_unit_m);
    std::vector<double> xy;
    for (int k = 0; k <= 64; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 64.0;
      const double x = t.x_m + half.x() * std::cos(a), y = t.y_m + half.y() * std::sin(a);
      const ScreenPoint s = camera.project({x, y, map.obstacle_height_m(x, y)});
      xy.push_back(s.x);
      xy.push_back(s.y);
    }
    stroke_with_halo(cr, xy, threat_colour(data, t.name), 1.6 * ui, true);
    if (is_pop_up(data, t.name)) {
      const ScreenPoint c = camera.project({t.x_m, t.y_m, map.obstacle_height_m(t.x_m, t.y_m)});
      draw_text(cr, c.x, c.y - 8.0 * ui, t.name.empty() ? "pop-up threat" : t.name,
                {.size_px = 12.0 * ui, .bold = true, .colour = {0.45, 0.2, 0.0}, .align_x = 0.5, .align_y = 1.0});
    }
  }
}

void axis_labels_along(cairo_t* cr, const PerspectiveCamera& camera, const Vec3& from, const Vec3& to,
                       const Vec3& outward, double value_from, double value_to, double label_scale,
                       const std::string& title, double ui, bool skip_first = false) {
  const auto ticks = nice_ticks(value_from * label_scale, value_to * label_scale, 6);
  const double step = nice_tick_step(value_from * label_scale, value_to * label_scale, 6);
  const TextStyle style{.size_px = 11.0 * ui};
  cairo_save(cr);
  set_colour(cr, FigurePalette::ink);
  cairo_set_line_width(cr, 1.0 * ui);
  const ScreenPoint a = camera.project(from), b = camera.project(to);
  cairo_move_to(cr, a.x, a.y);
  cairo_line_to(cr, b.x, b.y);
  cairo_stroke(cr);
  auto place = [&](double t, double distance_px, const std::string& text, const TextStyle& base) {
    const Vec3 p = from + t * (to - from);
    const ScreenPoint s = camera.project(p);
    const ScreenPoint o = camera.project(p + outward);
    Vec2 dir(o.x - s.x, o.y - s.y);
    dir = dir.norm() > 1e-9 ? Vec2(dir.normalized()) : Vec2(0.0, 1.0);
    cairo_move_to(cr, s.x, s.y);
    cairo_line_to(cr, s.x + 5.0 * ui * dir.x(), s.y + 5.0 * ui * dir.y());
    cairo_stroke(cr);
    TextStyle st = base;
    st.align_x = 0.5 - 0.5 * dir.x();
    st.align_y = 0.5 - 0.5 * dir.y();
    draw_text(cr, s.x + distance_px * dir.x(), s.y + distance_px * dir.y(), text, st);
  };
  for (double v : ticks) {
    // The vertical axis's first label would sit on the base edge's last one.
    if (skip_first && v == ticks.front()) continue;
    const double t = (v / label_scale - value_from) / (value_to - value_from);
    place(t, 8.0 * ui, format_tick(v, step), style);
  }
  TextStyle label = style;
  label.size_px = 13.0 * ui;
  place(0.5, 30.0 * ui, title, label);
  cairo_restore(cr);
}

void draw_box_axes(cairo_t* cr, const PerspectiveCamera& camera, const MapBounds& b, const SceneExtent& e,
                   const CameraSetup& setup, double ui) {
  const double cx = std::cos(setup.azimuth_rad), cy = std::sin(setup.azimuth_rad);
  // Label the two base edges nearest the camera and a vertical edge at a side corner.
  const double y_front = cy < 0.0 ? b.y_min_m : b.y_max_m;
  const double x_front = cx < 0.0 ? b.x_min_m : b.x_max_m;
  const double y_back = cy < 0.0 ? b.y_max_m : b.y_min_m;
  const double z0 = e.z_low_m;
  const double reach = 0.04 * std::max(b.width_m(), b.depth_m());
  axis_labels_along(cr, camera, {b.x_min_m, y_front, z0}, {b.x_max_m, y_front, z0},
                    {0.0, (cy < 0.0 ? -reach : reach), 0.0}, b.x_min_m, b.x_max_m, 1e-3, "x east (km)", ui);
  axis_labels_along(cr, camera, {x_front, b.y_min_m, z0}, {x_front, b.y_max_m, z0},
                    {(cx < 0.0 ? -reach : reach), 0.0, 0.0}, b.y_min_m, b.y_max_m, 1e-3, "y north (km)", ui);
  // Labels point away from the y axis so the two sets never meet at the corner.
  axis_labels_along(cr, camera, {x_front, y_back, z0}, {x_front, y_back, e.z_high_m},
                    {(cx < 0.0 ? -reach : reach), (cy < 0.0 ? reach : -reach), 0.0}, z0, e.z_high_m, 1.0,
                    "altitude (m)", ui, true);
}

/// What the view actually shows (a coarse sample of the surface, building tops, zone
/// walls, the paths, the base and the altitude axis), so the fit wastes no space on the
/// empty upper corners of the box.
std::vector<Vec3> drawn_points(const EquivalentDigitalMap& map, const RunPlotData& data, const SceneExtent& e,
                               const CameraSetup& setup) {
  const MapBounds& b = map.bounds();
  std::vector<Vec3> pts;
  const HeightGrid& fused = map.fused_grid_everywhere();
  for (int j = 0; j <= 24; ++j) {
    for (int i = 0; i <= 40; ++i) {
      const double x = b.x_min_m + b.width_m() * i / 40.0, y = b.y_min_m + b.depth_m() * j / 24.0;
      pts.emplace_back(x, y, fused.bilinear(x, y));
    }
  }
  for (int k = 0; k < 4; ++k) {
    pts.emplace_back((k & 1) ? b.x_max_m : b.x_min_m, (k & 2) ? b.y_max_m : b.y_min_m, e.z_low_m);
  }
  const double x_front = std::cos(setup.azimuth_rad) < 0.0 ? b.x_min_m : b.x_max_m;
  const double y_back = std::sin(setup.azimuth_rad) < 0.0 ? b.y_max_m : b.y_min_m;
  pts.emplace_back(x_front, y_back, e.z_high_m);
  for (const Building& bd : map.spec().buildings) {
    for (const Vec2& v : bd.footprint) pts.emplace_back(v.x(), v.y(), bd.height_m);
  }
  for (const NoFlyZone& z : map.spec().no_fly_zones) {
    const MapBounds f = z.footprint_bounds();
    const double top = std::min(z.ceiling_m, e.z_high_m);
    for (int k = 0; k < 4; ++k) {
      pts.emplace_back((k & 1) ? f.x_max_m : f.x_min_m, (k & 2) ? f.y_max_m : f.y_min_m, top);
    }
  }
  for (const auto* path : {&data.reference.points, &data.flown.points}) {
    pts.insert(pts.end(), path->begin(), path->end());
  }
  pts.push_back(data.start);
  pts.push_back(data.goal);
  return pts;
}

}  // namespace

double draw_perspective_panel(cairo_t* cr, const PixelRect& area, const EquivalentDigitalMap& map,
                              const RunPlotData& data, bool vector_output, double ui, const CameraSetup& setup) {
  const SceneExtent extent = scene_extent(map, data);
  const PixelRect view{area.x + 95.0 * ui, area.y + 10.0 * ui, area.width - 130.0 * ui, area.height - 55.0 * ui};
  PerspectiveCamera camera(map.bounds(), extent.z_low_m, extent.z_high_m, setup, view.x, view.y, view.width,
                           view.height);
  camera.fit_points(drawn_points(map, data, extent, setup), view.x, view.y, view.width, view.height);
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.width, area.height);
  cairo_clip(cr);
  SceneFaces faces(map, data, camera, extent);
  // About one mesh cell per 5 pixels, fewer for SVG (every quad is a path there).
  const int cells = std::clamp(int(view.width / 5.0), 20, vector_output ? 90 : 160);
  faces.add_terrain(cells);
  faces.add_buildings();
  faces.add_no_fly_zones();
  faces.draw(cr);
  draw_box_axes(cr, camera, map.bounds(), extent, setup, ui);
  draw_threat_cores(cr, camera, map, data, ui);

  const auto& track_path = main_path(data);
  const std::vector<double> track = ground_track(camera, map, track_path);
  if (track.size() >= 4) {
    cairo_save(cr);
    cairo_set_source_rgba(cr, 0.05, 0.05, 0.05, 0.45);
    cairo_set_line_width(cr, 1.2 * ui);
    cairo_move_to(cr, track[0], track[1]);
    for (std::size_t k = 2; k + 1 < track.size(); k += 2) cairo_line_to(cr, track[k], track[k + 1]);
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  drop_line(cr, camera, map, data.start, ui);
  drop_line(cr, camera, map, data.goal, ui);
  // Flown first and wider, the reference on top and thinner: where the two coincide both
  // stay visible (a red core in a green band).
  stroke_with_halo(cr, projected(camera, data.flown.points), FigurePalette::flown, 4.4 * ui, false);
  stroke_with_halo(cr, projected(camera, data.reference.points), FigurePalette::reference,
                   data.flown.empty() ? 2.8 * ui : 1.8 * ui, false, data.flown.empty());
  for (const Vec3& w : data.waypoints) {
    const ScreenPoint s = camera.project(w);
    draw_marker(cr, s.x, s.y, MarkerShape::Circle, 6.0 * ui, FigurePalette::flown);
  }
  for (const Vec3& r : data.replan_positions) {
    drop_line(cr, camera, map, r, ui);
    const ScreenPoint s = camera.project(r);
    draw_marker(cr, s.x, s.y, MarkerShape::Diamond, 13.0 * ui, FigurePalette::replan_event);
  }
  const ScreenPoint s = camera.project(data.start);
  const ScreenPoint g = camera.project(data.goal);
  draw_marker(cr, s.x, s.y, MarkerShape::Triangle, 16.0 * ui, {1.0, 1.0, 1.0});
  draw_marker(cr, g.x, g.y, MarkerShape::Star, 20.0 * ui, {1.0, 0.85, 0.1});
  const TextStyle tag{.size_px = 12.0 * ui, .bold = true, .align_y = 0.5};
  draw_text(cr, s.x + 11.0 * ui, s.y, "start", tag);
  draw_text(cr, g.x + 13.0 * ui, g.y, "goal", tag);
  cairo_restore(cr);
  return camera.vertical_exaggeration();
}

}  // namespace uavplan::plot
