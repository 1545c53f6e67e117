#include "uavplan/map/equivalent_digital_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/polygon.hpp"

namespace uavplan {

namespace {

// Threat field values below this many metres are not written into the grid: they are far
// below any clearance that matters and would otherwise make every threat touch every cell.
constexpr double threat_cutoff_m = 0.5;

void check_spec(const MapSpec& spec) {
  const MapBounds& b = spec.bounds;
  if (!(std::isfinite(b.x_min_m) && std::isfinite(b.x_max_m) && std::isfinite(b.y_min_m) &&
        std::isfinite(b.y_max_m)) ||
      !(b.x_max_m > b.x_min_m) || !(b.y_max_m > b.y_min_m)) {
    throw std::invalid_argument("map bounds must be finite with max > min");
  }
  if (!(spec.resolution_m > 0.0) || !std::isfinite(spec.resolution_m)) {
    throw std::invalid_argument("map resolution must be a positive finite number");
  }
  if (!(spec.horizontal_unit_m > 0.0) || !std::isfinite(spec.horizontal_unit_m)) {
    throw std::invalid_argument("horizontal unit must be a positive finite number");
  }
  const double nodes = HeightGrid::node_count(b, spec.resolution_m);
  if (nodes > EquivalentDigitalMap::max_grid_nodes) {
    throw std::invalid_argument("map grid would have " + std::to_string(nodes) +
                                " nodes, more than the limit of " +
                                std::to_string(EquivalentDigitalMap::max_grid_nodes));
  }
}

MapBounds unite(const MapBounds& a, const MapBounds& b) {
  return {std::min(a.x_min_m, b.x_min_m), std::max(a.x_max_m, b.x_max_m),
          std::min(a.y_min_m, b.y_min_m), std::max(a.y_max_m, b.y_max_m)};
}

}  // namespace

EquivalentDigitalMap::EquivalentDigitalMap(MapSpec spec)
    : spec_(std::move(spec)) {
  check_spec(spec_);
  const AnalyticTerrain terrain(spec_.base_terrain, spec_.peaks, spec_.horizontal_unit_m);
  build_ground(terrain);
}

EquivalentDigitalMap::EquivalentDigitalMap(MapSpec spec, const TerrainSource& ground)
    : spec_(std::move(spec)) {
  check_spec(spec_);
  build_ground(ground);
}

void EquivalentDigitalMap::build_ground(const TerrainSource& source) {
  ground_ = HeightGrid(spec_.bounds, spec_.resolution_m);
  for (std::size_t j = 0; j < ground_.rows(); ++j) {
    for (std::size_t i = 0; i < ground_.columns(); ++i) {
      ground_.at(i, j) = source.height_m(ground_.node_x_m(i), ground_.node_y_m(j));
    }
  }
  threat_field_ = HeightGrid(spec_.bounds, spec_.resolution_m, 0.0);
  fused_ = ground_;
  for (const Threat& t : spec_.threats) fuse_threat_into_grid(t);
  index_buildings();
}

void EquivalentDigitalMap::fuse_threat_into_grid(const Threat& threat) {
  const Vec2 half = threat.support_half_extent_m(threat_cutoff_m, spec_.horizontal_unit_m);
  const MapBounds box{threat.x_m - half.x(), threat.x_m + half.x(), threat.y_m - half.y(),
                      threat.y_m + half.y()};
  std::size_t i0, i1, j0, j1;
  threat_field_.node_range(box, i0, i1, j0, j1);
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double f = threat.height_m(threat_field_.node_x_m(i), threat_field_.node_y_m(j),
                                       spec_.horizontal_unit_m);
      // Eq. 11 sums the threat fields; eq. 12 takes the maximum with the ground.
      threat_field_.at(i, j) += f;
      fused_.at(i, j) = std::max(ground_.at(i, j), threat_field_.at(i, j));
    }
  }
}

void EquivalentDigitalMap::index_buildings() {
  const MapBounds& b = spec_.bounds;
  bucket_size_m_ = std::max(spec_.resolution_m, std::max(b.width_m(), b.depth_m()) / 128.0);
  bucket_columns_ = static_cast<std::size_t>(std::ceil(b.width_m() / bucket_size_m_)) + 1;
  bucket_rows_ = static_cast<std::size_t>(std::ceil(b.depth_m() / bucket_size_m_)) + 1;
  building_boxes_.clear();
  for (const Building& bd : spec_.buildings) building_boxes_.push_back(polygon_bounds(bd.footprint));

  auto bucket_span = [&](const MapBounds& box, std::size_t& c0, std::size_t& c1, std::size_t& r0,
                         std::size_t& r1) {
    auto cell = [&](double v, double origin, std::size_t count) {
      return static_cast<std::size_t>(
          std::clamp(std::floor((v - origin) / bucket_size_m_), 0.0, double(count - 1)));
    };
    c0 = cell(box.x_min_m, b.x_min_m, bucket_columns_);
    c1 = cell(box.x_max_m, b.x_min_m, bucket_columns_);
    r0 = cell(box.y_min_m, b.y_min_m, bucket_rows_);
    r1 = cell(box.y_max_m, b.y_min_m, bucket_rows_);
  };
  // Two passes (count, then fill) give a compact CSR layout with no per-bucket vectors.
  std::vector<std::uint32_t> counts(bucket_columns_ * bucket_rows_ + 1, 0);
  for (const MapBounds& box : building_boxes_) {
    std::size_t c0, c1, r0, r1;
    bucket_span(box, c0, c1, r0, r1);
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c) ++counts[r * bucket_columns_ + c + 1];
  }
  for (std::size_t k = 1; k < counts.size(); ++k) counts[k] += counts[k - 1];
  bucket_start_ = counts;
  bucket_items_.assign(counts.back(), 0);
  std::vector<std::uint32_t> cursor(counts.begin(), counts.end() - 1);
  for (std::uint32_t id = 0; id < building_boxes_.size(); ++id) {
    std::size_t c0, c1, r0, r1;
    bucket_span(building_boxes_[id], c0, c1, r0, r1);
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c) bucket_items_[cursor[r * bucket_columns_ + c]++] = id;
  }
}

double EquivalentDigitalMap::ground_height_m(double x_m, double y_m) const {
  return ground_.bilinear(x_m, y_m);
}

double EquivalentDigitalMap::threat_height_m(double x_m, double y_m) const {
  return threat_field_.bilinear(x_m, y_m);
}

std::optional<double> EquivalentDigitalMap::building_height_m(double x_m, double y_m) const {
  if (building_boxes_.empty() || !spec_.bounds.contains(x_m, y_m)) return std::nullopt;
  const auto c = static_cast<std::size_t>((x_m - spec_.bounds.x_min_m) / bucket_size_m_);
  const auto r = static_cast<std::size_t>((y_m - spec_.bounds.y_min_m) / bucket_size_m_);
  const std::size_t bucket = std::min(r, bucket_rows_ - 1) * bucket_columns_ +
                             std::min(c, bucket_columns_ - 1);
  std::optional<double> top;
  const Vec2 p(x_m, y_m);
  for (std::uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
    const std::uint32_t id = bucket_items_[k];
    const MapBounds& box = building_boxes_[id];
    if (!box.contains(x_m, y_m)) continue;
    const Building& bd = spec_.buildings[id];
    if (point_in_polygon(p, bd.footprint)) top = std::max(top.value_or(bd.height_m), bd.height_m);
  }
  return top;
}

double EquivalentDigitalMap::obstacle_height_m(double x_m, double y_m) const {
  const double h = fused_.bilinear(x_m, y_m);
  const auto building = building_height_m(x_m, y_m);
  return building ? std::max(h, *building) : h;
}

double EquivalentDigitalMap::threat_probability(const Vec3& p) const {
  double safe = 1.0;
  for (const Threat& t : spec_.threats) {
    safe *= 1.0 - t.probability(p.x(), p.y(), spec_.horizontal_unit_m);
  }
  return 1.0 - safe;
}

const NoFlyZone* EquivalentDigitalMap::no_fly_zone_at(const Vec3& p) const {
  for (const NoFlyZone& z : spec_.no_fly_zones) {
    if (z.contains(p)) return &z;
  }
  return nullptr;
}

void EquivalentDigitalMap::add_threat(const Threat& threat) {
  spec_.threats.push_back(threat);
  fuse_threat_into_grid(threat);
  const Vec2 half = threat.support_half_extent_m(threat_cutoff_m, spec_.horizontal_unit_m);
  mark_changed({threat.x_m - half.x(), threat.x_m + half.x(), threat.y_m - half.y(),
                threat.y_m + half.y()});
}

void EquivalentDigitalMap::add_no_fly_zone(const NoFlyZone& zone) {
  spec_.no_fly_zones.push_back(zone);
  mark_changed(zone.footprint_bounds());
}

void EquivalentDigitalMap::mark_changed(const MapBounds& box) {
  ++revision_;
  changed_ = changed_ ? unite(*changed_, box) : box;
}

}  // namespace uavplan
