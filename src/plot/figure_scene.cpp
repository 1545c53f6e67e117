#include "figure_scene.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/map/map_memory_budget.hpp"

namespace uavplan::plot {

SceneExtent scene_extent(const EquivalentDigitalMap& map, const RunPlotData& data) {
  // Every figure starts here, and reads every node: a map built where read is built whole.
  require_whole_map_within_budget(map.spec(), "a figure");
  SceneExtent e;
  const HeightGrid& ground = map.ground_grid();
  const HeightGrid& fused = map.fused_grid_everywhere();
  double g_low = std::numeric_limits<double>::infinity(), g_high = -g_low, f_high = -g_low;
  for (std::size_t j = 0; j < ground.rows(); ++j) {
    for (std::size_t i = 0; i < ground.columns(); ++i) {
      g_low = std::min(g_low, ground.at(i, j));
      g_high = std::max(g_high, ground.at(i, j));
      f_high = std::max(f_high, fused.at(i, j));
    }
  }
  if (!std::isfinite(g_low)) g_low = g_high = f_high = 0.0;
  double top = f_high;
  for (const Building& b : map.spec().buildings) top = std::max(top, b.height_m);
  for (const auto* path : {&data.reference.points, &data.flown.points}) {
    for (const Vec3& p : *path) top = std::max(top, p.z());
  }
  top = std::max({top, data.start.z(), data.goal.z()});
  if (data.ceiling.reference == Ceiling::Reference::AboveDatum) { top = std::max(top, data.ceiling.value_m); }
  e.ground_low_m = g_low;
  e.ground_high_m = std::max(g_high, g_low + 1.0);
  e.z_low_m = std::min(0.0, g_low);
  e.z_high_m = std::max(top, e.z_low_m + 1.0);
  return e;
}

bool is_pop_up(const RunPlotData& data, const std::string& name) {
  return std::find(data.pop_up_names.begin(), data.pop_up_names.end(), name) != data.pop_up_names.end();
}

RgbColour threat_colour(const RunPlotData& data, const std::string& name) {
  return is_pop_up(data, name) ? FigurePalette::pop_up : FigurePalette::static_threat;
}

RgbColour zone_colour(const RunPlotData& data, const std::string& name) {
  return is_pop_up(data, name) ? FigurePalette::pop_up : FigurePalette::no_fly_zone;
}

Vec2 threat_core_half_axes_m(const Threat& t, double unit_m) {
  // p = (b / (b + c dx^2 + d dy^2))^n = 1/2  <=>  c dx^2 + d dy^2 = b (2^(1/n) - 1).
  const double r2 = t.b * (std::pow(2.0, 1.0 / std::max(t.n, 1e-9)) - 1.0);
  return {std::sqrt(std::max(r2, 0.0) / std::max(t.c, 1e-12)) * unit_m,
          std::sqrt(std::max(r2, 0.0) / std::max(t.d, 1e-12)) * unit_m};
}

double threat_zone_excess_m(const EquivalentDigitalMap& map, double x, double y, const Threat** strongest) {
  const double unit = map.spec().horizontal_unit_m;
  double sum = 0.0, top = 0.0;
  const Threat* best = nullptr;
  for (const Threat& t : map.spec().threats) {
    const double h = t.height_m(x, y, unit);
    sum += h;
    if (h > top) {
      top = h;
      best = &t;
    }
  }
  if (strongest != nullptr) *strongest = best;
  if (best == nullptr) return -1.0;
  const double excess = sum - map.ground_height_m(x, y);
  // The probability gate, in metres so the zero level is the zone's outline.
  const double gate = (best->probability(x, y, unit) - 0.05) * 1.0e4;
  return std::min(excess, gate);
}

RgbColour building_colour(double height_m, double tallest_m, const Ceiling& ceiling) {
  if (ceiling.reference == Ceiling::Reference::AboveDatum && height_m > ceiling.value_m) { return {0.16, 0.16, 0.22}; }
  const double t = tallest_m > 0.0 ? std::clamp(height_m / tallest_m, 0.0, 1.0) : 0.5;
  return RgbColour{0.86, 0.87, 0.90}.mixed_with({0.36, 0.38, 0.46}, t);
}

bool ground_is_flat(const SceneExtent& extent) { return extent.ground_high_m - extent.ground_low_m <= 1.0 + 1e-9; }

std::vector<LegendEntry> run_legend_entries(const EquivalentDigitalMap& map, const RunPlotData& data,
                                            bool with_profile_lines) {
  using K = LegendEntry::Kind;
  std::vector<LegendEntry> out;
  if (!data.reference.empty()) out.push_back({K::Line, FigurePalette::reference, data.reference_label});
  if (!data.flown.empty()) out.push_back({K::Line, FigurePalette::flown, data.flown_label});
  if (!data.waypoints.empty()) {
    out.push_back({K::Marker, FigurePalette::flown, "final waypoints", MarkerShape::Circle});
  }
  out.push_back({K::Marker, {1.0, 1.0, 1.0}, "start", MarkerShape::Triangle});
  out.push_back({K::Marker, {1.0, 0.85, 0.1}, "goal", MarkerShape::Star});
  if (!data.replan_positions.empty()) {
    out.push_back({K::Marker, FigurePalette::replan_event, "replanning started", MarkerShape::Diamond});
  }
  if (with_profile_lines) return out;
  bool static_threat = false, pop_threat = false, static_zone = false, pop_zone = false;
  for (const Threat& t : map.spec().threats) (is_pop_up(data, t.name) ? pop_threat : static_threat) = true;
  for (const NoFlyZone& z : map.spec().no_fly_zones) (is_pop_up(data, z.name) ? pop_zone : static_zone) = true;
  if (static_threat) out.push_back({K::Patch, FigurePalette::static_threat.with_alpha(0.6), "threat zone"});
  if (pop_threat) out.push_back({K::Patch, FigurePalette::pop_up.with_alpha(0.7), "pop-up threat (in flight)"});
  if (static_zone) out.push_back({K::Patch, FigurePalette::no_fly_zone.with_alpha(0.35), "no-fly zone"});
  if (pop_zone) out.push_back({K::Patch, FigurePalette::pop_up.with_alpha(0.35), "new no-fly zone (in flight)"});
  if (!map.spec().buildings.empty()) out.push_back({K::Patch, building_colour(1.0, 2.0, {}), "building"});
  if (data.ceiling.reference == Ceiling::Reference::AboveDatum &&
      std::any_of(map.spec().buildings.begin(), map.spec().buildings.end(),
                  [&](const Building& b) { return b.height_m > data.ceiling.value_m; })) {
    out.push_back(
        {K::Patch, building_colour(data.ceiling.value_m + 1.0, 0.0, data.ceiling), "building above the ceiling"});
  }
  return out;
}

double ui_scale_for(FigureSize size) {
  return std::clamp(std::min(size.width_px / 1200.0, size.height_px / 800.0), 0.35, 3.0);
}

const std::vector<Vec3>& main_path(const RunPlotData& data) {
  return data.flown.empty() ? data.reference.points : data.flown.points;
}

}  // namespace uavplan::plot
