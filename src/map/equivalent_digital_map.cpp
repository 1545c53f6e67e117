#include "uavplan/map/equivalent_digital_map.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "uavplan/map/analytic_terrain.hpp"
#include "uavplan/map/grid_dilation.hpp"
#include "uavplan/map/lazy_fused_layer.hpp"
#include "uavplan/map/polygon.hpp"
#include "uavplan/map/shared_grid.hpp"
#include "uavplan/map/shape_intervals.hpp"
#include "uavplan/map/threat_node_bounds.hpp"

namespace uavplan {

namespace {

// Eq. 11 cut once, after the sum: the threat grid may leave out of the summed field at most
// threat_cutoff_m anywhere, however many threats there are. Each threat is written over the
// box outside which its own field is below threat_tail_m, so what it leaves out is below
// threat_tail_m at every point, and the tails of max_threats_within_cutoff threats (the
// scenario format's limits on map.threats and events together) sum to at most the cut-off.
// A threat's own field is not cut at 0.5 m any more: 400 threats of 0.49 m each are a
// 196 m field (finding M3). The cost of the small tail: a threat with n = 1 falls off as
// 1/r^2 and now reaches every node of most maps (the paper's did already at 0.5 m).
constexpr double threat_cutoff_m = 0.5;
constexpr double threat_tail_m = threat_cutoff_m / double(EquivalentDigitalMap::max_threats_within_cutoff);

/// On a map that samples its ground where read, ground_ and the fused grid it starts as
/// are the shape alone (zeros): a branch that reads them as the ground would read wrong
/// values, silently.
void require_ground_whole(bool ground_sampled_where_read, const char* where) {
  if (ground_sampled_where_read) {
    throw std::logic_error(std::string(where) + " reads the ground whole, but this map samples it where read");
  }
}

void check_spec(const MapSpec& spec, double margin_m, bool ground_sampled_whole = false) {
  const MapBounds& b = spec.bounds;
  if (!(std::isfinite(b.x_min_m) && std::isfinite(b.x_max_m) && std::isfinite(b.y_min_m) && std::isfinite(b.y_max_m)) ||
      !(b.x_max_m > b.x_min_m) || !(b.y_max_m > b.y_min_m)) {
    throw std::invalid_argument("map bounds must be finite with max > min");
  }
  if (!(spec.resolution_m > 0.0) || !std::isfinite(spec.resolution_m)) {
    throw std::invalid_argument("map resolution must be a positive finite number");
  }
  if (!(spec.horizontal_unit_m > 0.0) || !std::isfinite(spec.horizontal_unit_m)) {
    throw std::invalid_argument("horizontal unit must be a positive finite number");
  }
  if (!(margin_m >= 0.0 && margin_m <= EquivalentDigitalMap::max_lateral_margin_m)) {
    throw std::invalid_argument("lateral margin must be in [0, " +
                                std::to_string(EquivalentDigitalMap::max_lateral_margin_m) + "] m");
  }
  // Before anything is allocated: the budget bounds the map's size (the node cap of before).
  const double bytes = map_grid_bytes(spec, ground_sampled_whole);
  if (!(bytes <= spec.memory_budget_bytes)) {
    throw std::invalid_argument("map grids would take about " + std::to_string(std::llround(bytes / 1048576.0)) +
                                " MB, more than the memory budget of " +
                                std::to_string(std::llround(spec.memory_budget_bytes / 1048576.0)) + " MB");
  }
}

MapBounds unite(const MapBounds& a, const MapBounds& b) {
  return {std::min(a.x_min_m, b.x_min_m), std::max(a.x_max_m, b.x_max_m), std::min(a.y_min_m, b.y_min_m),
          std::max(a.y_max_m, b.y_max_m)};
}

MapBounds threat_box(const Threat& threat, double unit_m) {
  const Vec2 half = threat.support_half_extent_m(threat_tail_m, unit_m);
  return {threat.x_m - half.x(), threat.x_m + half.x(), threat.y_m - half.y(), threat.y_m + half.y()};
}

/// The nodes a threat is written over: every cell that meets its box has its four corners
/// in the window, and outside the window the threat is below threat_tail_m.
ThreatNodeBounds::Window window_of(const Threat& threat, double unit_m, const HeightGrid& grid) {
  ThreatNodeBounds::Window w;
  grid.node_range(threat_box(threat, unit_m), w.i0, w.i1, w.j0, w.j1);
  return w;
}

bool zone_holds_horizontally(const NoFlyZone& z, const Vec2& p, double margin_m) {
  if (z.shape == NoFlyZone::Shape::Circle) {
    const double r = z.radius_m + margin_m;
    return (p - z.centre).squaredNorm() <= r * r;
  }
  return distance_to_polygon(p, z.polygon) <= margin_m;
}

}  // namespace

EquivalentDigitalMap::EquivalentDigitalMap(MapSpec spec, double lateral_margin_m)
    : spec_(std::move(spec)), margin_m_(lateral_margin_m) {
  check_spec(spec_, margin_m_);
  if (spec_.elevation) {
    const HeightGrid& raster = spec_.elevation->grid();
    const HeightGrid probe(spec_.bounds, spec_.resolution_m);
    if (raster.spacing_m() == spec_.resolution_m && raster.columns() == probe.columns() &&
        raster.rows() == probe.rows() && raster.bounds().x_min_m == spec_.bounds.x_min_m &&
        raster.bounds().y_min_m == spec_.bounds.y_min_m) {
      // Already resampled to this grid: both envelopes are shared as they are (their
      // summaries are built), neither resampled again nor copied. The fused layer starts as
      // the ground, and the raster holds it too, so a threat that tops it copies it first.
      ground_ = spec_.elevation->shared_grid();
      low_ground_ = spec_.elevation->shared_low_grid();
      lazy_low_ground_ = spec_.elevation->lazy_low_grid();  // the spec holds the raster, so it lives as long
      fuse_layers();
    } else {
      build_ground(*spec_.elevation);
    }
    return;
  }
  const AnalyticTerrain terrain(spec_.base_terrain, spec_.peaks, spec_.horizontal_unit_m);
  if (ground_sampled_where_read(spec_)) {
    sample_ground_where_read(terrain);
  } else {
    build_ground(terrain);
  }
}

EquivalentDigitalMap::EquivalentDigitalMap(MapSpec spec, const TerrainSource& ground, double lateral_margin_m)
    : spec_(std::move(spec)), margin_m_(lateral_margin_m) {
  check_spec(spec_, margin_m_, true);
  build_ground(ground);
}

EquivalentDigitalMap EquivalentDigitalMap::with_lateral_margin(double lateral_margin_m,
                                                               std::span<const Threat> more_threats) const {
  check_spec(spec_, lateral_margin_m);
  EquivalentDigitalMap out(*this, lateral_margin_m, WithoutFloor{});
  bool raised = false;
  for (const Threat& t : more_threats) raised = out.record_threat(t).has_value() || raised;
  if (out.layer_ != nullptr) {
    // Fused where read: the copy's threats are listed, and its floor dilates their tiles.
    out.floor_.reset(out.layer_->fused_source(), out.floor_field(), lateral_margin_m);
  } else {
    require_ground_whole(out.lazy_ground_ != nullptr, "with_lateral_margin");
    out.floor_.reset(*out.fused_, lateral_margin_m);
    if (raised) writable(out.fused_).rebuild_summary();  // owned once raised: no copy
  }
  out.index_buildings();
  return out;
}

EquivalentDigitalMap::EquivalentDigitalMap(const EquivalentDigitalMap& other, double lateral_margin_m, WithoutFloor)
    : spec_(other.spec_),
      margin_m_(lateral_margin_m),
      ground_(other.ground_),
      low_ground_(other.low_ground_),
      lazy_low_ground_(other.lazy_low_ground_),
      lazy_ground_(other.lazy_ground_),
      lazy_low_owned_(other.lazy_low_owned_),
      threat_field_(other.threat_field_),
      fused_(other.fused_),
      layer_(other.layer_),
      revision_(other.revision_),
      changed_(other.changed_) {}

void EquivalentDigitalMap::build_ground(const TerrainSource& source) {
  HeightGrid ground(spec_.bounds, spec_.resolution_m);
  source.sample_nodes(ground);
  ground.rebuild_summary();
  HeightGrid low(spec_.bounds, spec_.resolution_m);
  source.sample_low_nodes(low);
  // Held once where the envelopes agree at every node (flat ground, a source exact at
  // its nodes): compared bit for bit.
  bool same = true;
  for (std::size_t j = 0; j < low.rows() && same; ++j) {
    for (std::size_t i = 0; i < low.columns() && same; ++i) {
      same = std::bit_cast<std::uint64_t>(std::as_const(low).at(i, j)) ==
             std::bit_cast<std::uint64_t>(std::as_const(ground).at(i, j));
    }
  }
  ground_ = std::make_shared<HeightGrid>(std::move(ground));  // made non-const: see writable()
  if (same) {
    low_ground_ = ground_;
  } else {
    low.rebuild_summary();
    low_ground_ = std::make_shared<HeightGrid>(std::move(low));
  }
  fuse_layers();
}

void EquivalentDigitalMap::sample_ground_where_read(const AnalyticTerrain& terrain) {
  // The shape alone: calloc's zeros, never written, so none of its pages is touched.
  ground_ = std::make_shared<HeightGrid>(spec_.bounds, spec_.resolution_m);
  auto ground = std::make_shared<LazyDilatedGrid>();
  ground->reset(std::make_shared<const AnalyticGroundFiller>(terrain, AnalyticGroundFiller::Envelope::ground),
                *ground_);
  auto low = std::make_shared<LazyDilatedGrid>();
  low->reset(std::make_shared<const AnalyticGroundFiller>(terrain, AnalyticGroundFiller::Envelope::low), *ground_);
  lazy_ground_ = std::move(ground);
  lazy_low_owned_ = std::move(low);
  lazy_low_ground_ = lazy_low_owned_.get();
  fuse_layers();
}

void EquivalentDigitalMap::fuse_layers() {
  // The fused layer starts as the ground itself: ground_ holds it too, so writable() copies
  // it before the first threat that tops the ground writes a node, and a map without such a
  // threat (a city) holds one grid for both.
  fused_ = ground_;
  // A small planning map is dilated whole, at once: a search reads much of it, and a query
  // of a grid dilated everywhere skips the tile checks (measured: lazily, the paper
  // missions took 1.3x (mountain) and 1.3x (city) the time; docs/performance.md). A large
  // one is read along a corridor, and is dilated there (FloorBuild), as the maps derived
  // from it in flight are; its threats are fused there too (LazyFusedLayer), so a pop-up
  // with a long tail is not written over the whole map by the flight and again by its judge.
  if (floor_built_where_read(spec_)) {
    std::vector<LazyFusedLayer::Recorded> threats;
    for (const Threat& t : spec_.threats) threats.push_back({t, window_of(t, spec_.horizontal_unit_m, *ground_)});
    layer_ = std::make_shared<const LazyFusedLayer>(ground_, spec_.horizontal_unit_m, std::move(threats), lazy_ground_);
    floor_.reset(layer_->fused_source(), floor_field(), margin_m_);
    index_buildings();
    return;
  }
  require_ground_whole(lazy_ground_ != nullptr, "fuse_layers");
  threat_field_ = std::make_shared<HeightGrid>(spec_.bounds, spec_.resolution_m, 0.0);
  bool raised = false;
  for (const Threat& t : spec_.threats) raised = fuse_threat_into_grid(t).has_value() || raised;
  floor_.reset(*fused_, margin_m_);
  (void)floor_.everywhere(floor_field());
  if (raised) writable(fused_).rebuild_summary();  // else it is the ground's, built with it
  index_buildings();
}

std::optional<MapBounds> EquivalentDigitalMap::fuse_threat_into_grid(const Threat& threat) {
  const ThreatNodeBounds::Window w = window_of(threat, spec_.horizontal_unit_m, *ground_);
  if (layer_ != nullptr) {
    // Listed, not written: the copies that record the same threat share the new layer.
    layer_ = layer_->with_threat(threat, w);
    const HeightGrid& g = *ground_;
    return MapBounds{g.node_x_m(w.i0), g.node_x_m(w.i1), g.node_y_m(w.j0), g.node_y_m(w.j1)};
  }
  require_ground_whole(lazy_ground_ != nullptr, "fuse_threat_into_grid");
  HeightGrid& field = writable(threat_field_);
  const HeightGrid& ground = *ground_;
  HeightGrid* fused = nullptr;  // owned at its first change: a threat under the ground copies nothing
  // Each corner of the window's cells is bounded from above by the threat's raised values.
  ThreatNodeBounds values(threat, spec_.horizontal_unit_m, field, w);
  std::size_t ci0 = w.i1 + 1, ci1 = 0, cj0 = w.j1 + 1, cj1 = 0;
  for (std::size_t j = w.j0; j <= w.j1; ++j) {
    const std::span<const double> row = values.next_row();
    for (std::size_t i = w.i0; i <= w.i1; ++i) {
      // Eq. 11 sums the threat fields; eq. 12 takes the maximum with the ground. A sum of
      // node values each bounding its threat over every cell bounds the sum (the
      // interpolant is linear in its node values).
      field.at(i, j) += row[i - w.i0];
      // Read through const: a non-const read would mark the grid's block summary stale.
      const double top = std::max(ground.at(i, j), std::as_const(field).at(i, j));
      // Compared bit for bit: a node whose value stands needs no new dilation.
      if (std::bit_cast<std::uint64_t>(top) == std::bit_cast<std::uint64_t>(fused_->at(i, j))) { continue; }
      if (fused == nullptr) fused = &writable(fused_);
      fused->at(i, j) = top;
      ci0 = std::min(ci0, i), ci1 = std::max(ci1, i), cj0 = std::min(cj0, j), cj1 = std::max(cj1, j);
    }
  }
  if (ci0 > ci1) return std::nullopt;
  return MapBounds{field.node_x_m(ci0), field.node_x_m(ci1), field.node_y_m(cj0), field.node_y_m(cj1)};
}

namespace {

/// The bucket along an axis holding v. Monotonic in v, and the same function files a
/// building and finds it: a point in a building's box always lands in one of its buckets.
/// (A multiply, not a division and a floor: this runs for every clearance query in a city.)
inline std::size_t bucket_of(double v, double origin, double per_m, std::size_t count) noexcept {
  const double f = (v - origin) * per_m;
  if (!(f > 0.0)) return 0;  // also NaN
  return f < double(count - 1) ? static_cast<std::size_t>(f) : count - 1;
}

}  // namespace

void EquivalentDigitalMap::bucket_span(const MapBounds& box, std::size_t& c0, std::size_t& c1, std::size_t& r0,
                                       std::size_t& r1) const noexcept {
  const MapBounds& b = spec_.bounds;
  c0 = bucket_of(box.x_min_m, b.x_min_m, buckets_per_m_, bucket_columns_);
  c1 = bucket_of(box.x_max_m, b.x_min_m, buckets_per_m_, bucket_columns_);
  r0 = bucket_of(box.y_min_m, b.y_min_m, buckets_per_m_, bucket_rows_);
  r1 = bucket_of(box.y_max_m, b.y_min_m, buckets_per_m_, bucket_rows_);
}

void EquivalentDigitalMap::index_buildings() {
  const MapBounds& b = spec_.bounds;
  const double bucket_size_m = std::max(spec_.resolution_m, std::max(b.width_m(), b.depth_m()) / 128.0);
  buckets_per_m_ = 1.0 / bucket_size_m;
  bucket_columns_ = static_cast<std::size_t>(std::ceil(b.width_m() / bucket_size_m)) + 1;
  bucket_rows_ = static_cast<std::size_t>(std::ceil(b.depth_m() / bucket_size_m)) + 1;
  building_boxes_.clear();
  for (const Building& bd : spec_.buildings) building_boxes_.push_back(polygon_bounds(bd.footprint).grown(margin_m_));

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
  building_first_bucket_.clear();
  for (std::uint32_t id = 0; id < building_boxes_.size(); ++id) {
    std::size_t c0, c1, r0, r1;
    bucket_span(building_boxes_[id], c0, c1, r0, r1);
    building_first_bucket_.emplace_back(c0, r0);
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c) bucket_items_[cursor[r * bucket_columns_ + c]++] = id;
  }
}

template <class F>
void EquivalentDigitalMap::for_buildings_near(const MapBounds& box, F&& f) const {
  if (building_boxes_.empty()) return;
  std::size_t c0, c1, r0, r1;
  bucket_span(box, c0, c1, r0, r1);
  for (std::size_t r = r0; r <= r1; ++r) {
    for (std::size_t c = c0; c <= c1; ++c) {
      const std::size_t bucket = r * bucket_columns_ + c;
      for (std::uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
        const std::uint32_t id = bucket_items_[k];
        const MapBounds& bb = building_boxes_[id];
        if (!bb.overlaps(box)) continue;
        // A building spans several buckets: visit it only in the first bucket the two
        // boxes share, so it is seen once without a visited set.
        const auto [bc0, br0] = building_first_bucket_[id];
        if (c != std::max(c0, bc0) || r != std::max(r0, br0)) continue;
        if (f(id)) return;
      }
    }
  }
}

template <class F>
void EquivalentDigitalMap::for_buildings_at(const Vec2& p, F&& f) const {
  if (building_boxes_.empty()) return;
  // for_buildings_near of the point's box, for one bucket: a point lies in a single one,
  // where every building it can see is in its first shared bucket. (Every clearance query
  // of a city's search and DE fitness comes here.)
  const MapBounds& b = spec_.bounds;
  const std::size_t bucket = bucket_of(p.y(), b.y_min_m, buckets_per_m_, bucket_rows_) * bucket_columns_ +
                             bucket_of(p.x(), b.x_min_m, buckets_per_m_, bucket_columns_);
  for (std::uint32_t k = bucket_start_[bucket]; k < bucket_start_[bucket + 1]; ++k) {
    const std::uint32_t id = bucket_items_[k];
    if (building_boxes_[id].contains(p.x(), p.y()) && f(id)) return;
  }
}

double EquivalentDigitalMap::ground_height_m(double x_m, double y_m) const {
  if (lazy_ground_) return lazy_ground_->at_point(*ground_, x_m, y_m).bilinear(x_m, y_m);
  return ground_->bilinear(x_m, y_m);
}

double EquivalentDigitalMap::low_ground_height_m(double x_m, double y_m) const {
  if (lazy_low_ground_ != nullptr) return lazy_low_ground_->at_point(*ground_, x_m, y_m).bilinear(x_m, y_m);
  return low_ground_->bilinear(x_m, y_m);
}

double EquivalentDigitalMap::threat_height_m(double x_m, double y_m) const {
  if (layer_ != nullptr) return layer_->threat_at_point(x_m, y_m).bilinear(x_m, y_m);
  return threat_field_->bilinear(x_m, y_m);
}

const HeightGrid& EquivalentDigitalMap::threat_grid_everywhere() const {
  return layer_ != nullptr ? layer_->threat_everywhere() : *threat_field_;
}

const HeightGrid& EquivalentDigitalMap::fused_grid_everywhere() const {
  return layer_ != nullptr ? layer_->fused_everywhere() : *fused_;
}

const HeightGrid& EquivalentDigitalMap::fused_grid_over(const MapBounds& box) const {
  return layer_ != nullptr ? layer_->fused_over(box) : *fused_;
}

const HeightGrid& EquivalentDigitalMap::fused_over(const PathPiece& piece) const {
  return layer_ != nullptr ? layer_->fused_over(piece) : *fused_;
}

const HeightGrid& EquivalentDigitalMap::fused_at_point(double x_m, double y_m) const {
  return layer_ != nullptr ? layer_->fused_at_point(x_m, y_m) : *fused_;
}

std::optional<EquivalentDigitalMap::TileCounts> EquivalentDigitalMap::fused_tiles() const {
  if (layer_ == nullptr) return std::nullopt;
  return TileCounts{layer_->fused_tiles_filled(), layer_->fused_tile_count()};
}

std::optional<EquivalentDigitalMap::TileCounts> EquivalentDigitalMap::ground_tiles() const {
  if (lazy_ground_ == nullptr) return std::nullopt;
  return TileCounts{lazy_ground_->tiles_filled(), lazy_ground_->tile_count()};
}

std::optional<EquivalentDigitalMap::TileCounts> EquivalentDigitalMap::floor_tiles() const {
  if (layer_ == nullptr) return std::nullopt;  // dilated whole with the fusion
  return TileCounts{floor_.tiles_filled(), floor_.tile_count()};
}

double EquivalentDigitalMap::threat_tail_bound_m() const noexcept {
  return double(spec_.threats.size()) * threat_tail_m;
}

std::optional<double> EquivalentDigitalMap::building_height_m(double x_m, double y_m) const {
  std::optional<double> top;
  const Vec2 p(x_m, y_m);
  for_buildings_at(p, [&](std::uint32_t id) {
    const Building& bd = spec_.buildings[id];
    if (point_in_polygon(p, bd.footprint)) top = std::max(top.value_or(bd.height_m), bd.height_m);
    return false;
  });
  return top;
}

double EquivalentDigitalMap::obstacle_height_m(double x_m, double y_m) const {
  const double h = fused_at_point(x_m, y_m).bilinear(x_m, y_m);
  const auto building = building_height_m(x_m, y_m);
  return building ? std::max(h, *building) : h;
}

template <class Counts>
double EquivalentDigitalMap::with_roofs_near(const Vec2& p, double h, Counts counts) const {
  for_buildings_at(p, [&](std::uint32_t id) {
    const Building& bd = spec_.buildings[id];
    if (bd.height_m > h && counts(bd.height_m) && distance_to_polygon(p, bd.footprint) <= margin_m_) {
      h = bd.height_m;
    }
    return false;
  });
  return h;
}

double EquivalentDigitalMap::clearance_floor_m(double x_m, double y_m) const {
  return with_roofs_near(Vec2(x_m, y_m), floor_.at_point(floor_field(), x_m, y_m).bilinear(x_m, y_m),
                         [](double) { return true; });
}

void EquivalentDigitalMap::clearance_shortfalls_m(std::span<const Vec3> points, double need_m,
                                                  std::span<double> shortfalls) const {
  assert(shortfalls.size() >= points.size());
  if (points.empty()) return;
  // One readiness check for the points' box instead of one per point; a NaN coordinate
  // has no box and reads wherever a point query would (everywhere).
  MapBounds box{points[0].x(), points[0].x(), points[0].y(), points[0].y()};
  bool finite = true;
  for (const Vec3& p : points) {
    finite = finite && p.x() == p.x() && p.y() == p.y();
    box.x_min_m = std::min(box.x_min_m, p.x());
    box.x_max_m = std::max(box.x_max_m, p.x());
    box.y_min_m = std::min(box.y_min_m, p.y());
    box.y_max_m = std::max(box.y_max_m, p.y());
  }
  // A long leg's samples span a box much larger than the cells round them: each point is
  // then made ready on its own, as clearance_floor_m would.
  const bool one_by_one = finite && floor_.too_wide_to_fill(box);
  if (one_by_one) {
    for (const Vec3& p : points) (void)floor_.at_point(floor_field(), p.x(), p.y());
  }
  const HeightGrid& grid = one_by_one ? floor_.at_point(floor_field(), box.x_min_m, box.y_min_m)
                                      : (finite ? floor_.over(floor_field(), box) : floor_.everywhere(floor_field()));
  // need - (z - h) is monotone in h and the floor is the highest of the grid and the roofs
  // within the margin, so the shortfall is the largest of theirs and of 0: a roof whose
  // own is at most 0 cannot change it and needs no distance (nor do those under the
  // floor so far, as in clearance_floor_m: a NaN roof never counts).
  if (building_boxes_.empty()) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec3& p = points[k];
      shortfalls[k] = clearance_shortfall_m(need_m - (p.z() - grid.bilinear(p.x(), p.y())));
    }
    return;
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec3& p = points[k];
    const double h = with_roofs_near(horizontal(p), grid.bilinear(p.x(), p.y()),
                                     [&](double top) { return !(need_m - (p.z() - top) <= 0.0); });
    shortfalls[k] = clearance_shortfall_m(need_m - (p.z() - h));
  }
}

bool EquivalentDigitalMap::floor_clears(double x_m, double y_m, double z_m, double need_m) const {
  // z - h is monotone in h, so z - (the floor) >= need holds exactly when it holds for the
  // grid and for every building within the margin: only a roof that would break it needs
  // its distance, and the first such decides.
  // (A roof that is not above the grid never counts, as in clearance_floor_m: a NaN one.)
  const double h = floor_.at_point(floor_field(), x_m, y_m).bilinear(x_m, y_m);
  if (!(z_m - h >= need_m)) return false;
  const Vec2 p(x_m, y_m);
  bool clear = true;
  for_buildings_at(p, [&](std::uint32_t id) {
    const Building& bd = spec_.buildings[id];
    if (bd.height_m > h && !(z_m - bd.height_m >= need_m) && distance_to_polygon(p, bd.footprint) <= margin_m_) {
      clear = false;
    }
    return !clear;
  });
  return clear;
}

PieceExtremum EquivalentDigitalMap::max_floor_excess(const PathPiece& piece, const PieceQuery& query) const {
  return max_excess(piece, query, floor_.over(floor_field(), piece), margin_m_);
}

PieceExtremum EquivalentDigitalMap::max_obstacle_excess(const PathPiece& piece, const PieceQuery& query) const {
  return max_excess(piece, query, fused_over(piece), 0.0);
}

PieceExtremum EquivalentDigitalMap::max_excess(const PathPiece& piece, const PieceQuery& query, const HeightGrid& grid,
                                               double margin_m) const {
  PieceExtremum best = grid.max_on_piece(piece, 1.0, -1.0, query);
  if (best.value > query.decide_at || building_boxes_.empty()) return best;
  PieceIntervals near;
  double piece_z_min, piece_z_max;
  piece.z.range(0.0, 1.0, piece_z_min, piece_z_max);
  for_buildings_near(piece.horizontal_bounds(), [&](std::uint32_t id) {
    const Building& bd = spec_.buildings[id];
    // Its roof minus the piece's lowest altitude bounds what it can add: a roof that cannot
    // beat the best so far (or decide the query) needs no geometry.
    const double most = bd.height_m - piece_z_min;
    if (!(most > best.value) || (!query.precise && !(most > query.decide_at))) return false;
    // A roof above the whole piece by more than decide_at decides a decision wherever the
    // piece meets its grown footprint, so only whether it does matters, not where (in a
    // city most refusals are a leg by a tower). The value is then the least excess there.
    const double least = bd.height_m - piece_z_max;
    if (!query.precise && margin_m > 0.0 && !piece.is_arc() && least > query.decide_at) {
      if (!line_near_polygon(piece.from, piece.to, bd.footprint, margin_m)) return false;
      best = {least, 0.5, std::int64_t(id)};
      return true;
    }
    intervals_near_polygon(piece, bd.footprint, margin_m, near);
    for (const auto& [u0, u1] : near) {
      // Within the grown footprint the floor is the roof: the deepest point of the track
      // there is where the altitude is lowest.
      const double za = piece.z.at(u0);
      const double zb = piece.z.at(u1);
      double u = za <= zb ? u0 : u1;
      double z_min = std::min(za, zb);
      if (piece.z.c2 > 0.0) {
        const double v = -piece.z.c1 / (2.0 * piece.z.c2);
        if (v > u0 && v < u1 && piece.z.at(v) < z_min) {
          u = v;
          z_min = piece.z.at(v);
        }
      }
      const double excess = bd.height_m - z_min;
      if (excess > best.value) best = {excess, u, std::int64_t(id)};
    }
    return best.value > query.decide_at;
  });
  return best;
}

double EquivalentDigitalMap::floor_node_upper_bound_m(const MapBounds& box) const {
  // The nodes of node_range(box) lie within a cell of the box. A NaN node makes the
  // dilation near it +inf (max_on_piece's "never clear"), so it bounds nothing.
  const MapBounds reach = floor_.reach(box.grown(ground_->spacing_m()));
  const HeightGrid& fused = fused_grid_over(reach);
  std::size_t i0, i1, j0, j1;
  fused.node_range(reach, i0, i1, j0, j1);
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double v = fused.at(i, j);
      if (!(v == v)) return std::numeric_limits<double>::infinity();
      top = std::max(top, v);
    }
  }
  return top;
}

double EquivalentDigitalMap::floor_upper_bound_m(const MapBounds& box) const {
  // The summary of a box this wide is never read (more blocks than it bounds): +inf, as
  // summary_max_in would say once the box had been dilated for nothing.
  if (floor_.too_wide_to_fill(box)) return std::numeric_limits<double>::infinity();
  double top = floor_.over(floor_field(), box).summary_max_in(box);
  if (!(top < std::numeric_limits<double>::infinity())) return std::numeric_limits<double>::infinity();
  // Within a building's grown footprint the floor is its roof.
  for_buildings_near(box, [&](std::uint32_t id) {
    top = std::max(top, spec_.buildings[id].height_m);
    return false;
  });
  return top;
}

PieceExtremum EquivalentDigitalMap::max_height_above_ground(const PathPiece& piece, const PieceQuery& query) const {
  const HeightGrid& low = lazy_low_ground_ != nullptr ? lazy_low_ground_->over(*ground_, piece) : *low_ground_;
  return low.max_on_piece(piece, -1.0, 1.0, query);
}

double EquivalentDigitalMap::threat_probability(const Vec3& p) const {
  double safe = 1.0;
  for (const Threat& t : spec_.threats) { safe *= 1.0 - t.probability(p.x(), p.y(), spec_.horizontal_unit_m); }
  if (spec_.threat_grid) safe *= 1.0 - spec_.threat_grid->probability(p.x(), p.y());
  return 1.0 - safe;
}

void EquivalentDigitalMap::threat_probabilities(std::span<const Vec3> points, std::span<double> out) const {
  // Each point's product in threat_probability's order, so the same bits; threats outside,
  // so the inner loop over the points is one threat's arithmetic.
  const std::size_t n = points.size();
  for (std::size_t k = 0; k < n; ++k) out[k] = 1.0;
  for (const Threat& t : spec_.threats) {
    for (std::size_t k = 0; k < n; ++k) {
      out[k] *= 1.0 - t.probability(points[k].x(), points[k].y(), spec_.horizontal_unit_m);
    }
  }
  if (const ThreatGrid* grid = spec_.threat_grid.get()) {
    for (std::size_t k = 0; k < n; ++k) out[k] *= 1.0 - grid->probability(points[k].x(), points[k].y());
  }
  for (std::size_t k = 0; k < n; ++k) out[k] = 1.0 - out[k];
}

const NoFlyZone* EquivalentDigitalMap::no_fly_zone_at(const Vec3& p, double band_allowance_m) const {
  for (const NoFlyZone& z : spec_.no_fly_zones) {
    if (p.z() < z.floor_m - band_allowance_m || p.z() > z.ceiling_m + band_allowance_m) continue;
    if (zone_holds_horizontally(z, horizontal(p), margin_m_)) return &z;
  }
  return nullptr;
}

double EquivalentDigitalMap::obstacle_distance_m(const Vec3& p, double level_m, double search_m) const {
  double best = search_m;
  const Vec2 q = horizontal(p);
  for_buildings_near(MapBounds{q.x(), q.x(), q.y(), q.y()}.grown(search_m), [&](std::uint32_t id) {
    const Building& bd = spec_.buildings[id];
    if (bd.height_m > level_m) best = std::min(best, distance_to_polygon(q, bd.footprint));
    return false;
  });
  // The height field: rings out to the current best (a report, not a check).
  constexpr int rings = 40;
  constexpr int spokes = 72;
  // No node of the disc's box above the level (with room for the rounding of the
  // bilinear blend): no ring can hit, the answer is the same without walking them. Most
  // samples of a piece that passes one obstacle end here.
  // Only while the box holds fewer nodes than the rings sample, so that the check never
  // costs more than what it saves (a wide margin on a fine grid).
  const HeightGrid& fused = fused_grid_over(MapBounds{q.x(), q.x(), q.y(), q.y()}.grown(best));
  const double side_nodes = 2.0 * best / fused.spacing_m() + 2.0;
  if (side_nodes * side_nodes <= double(rings * spokes)) {
    const double top = fused.max_node_in(MapBounds{q.x(), q.x(), q.y(), q.y()}.grown(best));
    if (top < level_m - 1e-9 * (1.0 + std::abs(level_m))) return best;
  }
  struct Spoke {
    double c, s;
  };
  static const std::array<Spoke, spokes> directions = [] {
    std::array<Spoke, spokes> d{};
    for (int a = 0; a < spokes; ++a) {
      const double ang = 2.0 * std::numbers::pi * a / spokes;
      d[a] = {std::cos(ang), std::sin(ang)};
    }
    return d;
  }();
  for (int k = 0; k <= rings; ++k) {
    const double r = best * double(k) / rings;
    bool hit = false;
    for (int a = 0; a < (k == 0 ? 1 : spokes) && !hit; ++a) {
      hit = fused.bilinear(q.x() + r * directions[a].c, q.y() + r * directions[a].s) > level_m;
    }
    if (hit) return r;
  }
  return best;
}

std::optional<MapBounds> EquivalentDigitalMap::record_threat(const Threat& threat) {
  spec_.threats.push_back(threat);
  const std::optional<MapBounds> raised = fuse_threat_into_grid(threat);
  // Exposure changes wherever the threat field was written, raised or not.
  mark_changed(threat_box(threat, spec_.horizontal_unit_m).grown(margin_m_));
  return raised;
}

void EquivalentDigitalMap::add_threat(const Threat& threat) {
  // A long-tailed threat reaches most of the map, but it only raises the nodes where it
  // tops the ground: the floor is dilated again round those alone.
  refresh_after_raise(record_threat(threat));
}

void EquivalentDigitalMap::refresh_after_raise(const std::optional<MapBounds>& raised) {
  if (!raised) return;
  if (layer_ != nullptr) {
    // The fused tiles are the new layer's, filled where read: the floor reads them.
    floor_.forget(floor_field(), *raised, layer_->fused_source());
    return;
  }
  require_ground_whole(lazy_ground_ != nullptr, "refresh_after_raise");
  floor_.forget(*fused_, *raised);
  writable(fused_).rebuild_summary();  // owned since it was raised: no copy
}

void EquivalentDigitalMap::add_no_fly_zone(const NoFlyZone& zone) {
  spec_.no_fly_zones.push_back(zone);
  mark_changed(zone.footprint_bounds().grown(margin_m_));
}

void EquivalentDigitalMap::mark_changed(const MapBounds& box) {
  ++revision_;
  changed_ = changed_ ? unite(*changed_, box) : box;
}

}  // namespace uavplan
