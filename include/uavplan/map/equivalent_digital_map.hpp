#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/lazy_dilated_grid.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/map/map_spec.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {

class AnalyticTerrain;
class LazyFusedLayer;

/// The equivalent digital map of eq. 12: the ground and the threat field held once in
/// grids (bilinear between nodes), buildings and no-fly zones kept as exact geometry.
/// The analytic layers (eqs. 8-11) are not sampled at the nodes but bounded: the node
/// values are raised so that the bilinear surface is at or above the formula everywhere
/// in every cell, a feature narrower than a cell or a crest between nodes included
/// (cell_raises.hpp; the threat field within threat_tail_bound_m, below).
/// Threats and no-fly zones discovered in flight are fused in place: only the grid cells
/// a new threat reaches are touched, and the changed region is tracked for replanners.
///
/// The configuration space of SPEC §4.1 is built here, once: the fused grid dilated by
/// the lateral margin (grid_dilation.hpp) and a building index over footprints grown by
/// it; no-fly footprints are buffered exactly at query time. A pop-up threat forgets the
/// floor only where it can change it, and that is dilated again where a query next reads
/// (LazyDilatedGrid). A large planning map is dilated where it is read too
/// (MapSpec::floor_build), with the same values; its size is bounded by the memory its grids
/// take (MapSpec::memory_budget_bytes, map_memory_budget.hpp). Such a map fuses its threats
/// where they are read as well (LazyFusedLayer): a threat recorded is listed, and the
/// fused grid's and the threat field's tiles take it when first read, with the same values.
/// Over analytic ground (no raster) such a map samples the ground and its low envelope where
/// they are read as well (AnalyticGroundFiller), bit for bit the whole sampling: a map of
/// 10^9 nodes holds the tiles its queries read (docs/performance.md, "Scaling").
class EquivalentDigitalMap final : public MapQuery {
 public:
  /// Largest lateral margin accepted, metres (a margin is a safety distance, not a
  /// planning-area change).
  static constexpr double max_lateral_margin_m = 5000.0;
  /// Threats (static and fused in flight) whose left-out tails stay within eq. 11's 0.5 m
  /// cut-off in total (the scenario format's 10,000 threats and 10,000 events).
  static constexpr std::size_t max_threats_within_cutoff = 20000;

  /// Ground from the spec's elevation raster when it has one, else from its analytic
  /// layers (eqs. 8-9).
  explicit EquivalentDigitalMap(MapSpec spec, double lateral_margin_m = 0.0);
  /// Ground from any source (a DEM, say); the spec's base terrain and peaks are ignored.
  EquivalentDigitalMap(MapSpec spec, const TerrainSource& ground, double lateral_margin_m = 0.0);

  /// The same map (with every change fused so far) inflated by another margin: the
  /// flown track is judged with the bare margin, a plan with the tracking allowance too.
  /// `more_threats` are fused first, as add_threat would, but the grid is dilated once
  /// (a threat known before the judged track begins costs no second dilation).
  EquivalentDigitalMap with_lateral_margin(double lateral_margin_m, std::span<const Threat> more_threats = {}) const;

  const MapBounds& bounds() const override { return spec_.bounds; }
  double resolution_m() const override { return spec_.resolution_m; }
  double ground_height_m(double x_m, double y_m) const override;
  double low_ground_height_m(double x_m, double y_m) const override;
  double obstacle_height_m(double x_m, double y_m) const override;
  double threat_probability(const Vec3& p) const override;
  void threat_probabilities(std::span<const Vec3> points, std::span<double> out) const override;

  double lateral_margin_m() const override { return margin_m_; }
  double clearance_floor_m(double x_m, double y_m) const override;
  void clearance_shortfalls_m(std::span<const Vec3> points, double need_m, std::span<double> shortfalls) const override;
  bool floor_clears(double x_m, double y_m, double z_m, double need_m) const override;
  PieceExtremum max_floor_excess(const PathPiece& piece, const PieceQuery& query) const override;
  double floor_upper_bound_m(const MapBounds& box) const override;
  PieceExtremum max_obstacle_excess(const PathPiece& piece, const PieceQuery& query) const override;
  PieceExtremum max_height_above_ground(const PathPiece& piece, const PieceQuery& query) const override;
  std::span<const NoFlyZone> no_fly_zones() const override { return spec_.no_fly_zones; }
  const NoFlyZone* no_fly_zone_at(const Vec3& p, double band_allowance_m) const override;
  double obstacle_distance_m(const Vec3& p, double level_m, double search_m) const override;

  /// The threat grid at a point, metres: at or above the sum of the threat fields (eq. 11)
  /// less threat_tail_bound_m().
  double threat_height_m(double x_m, double y_m) const;
  /// The most the threat grid can read below eq. 11's sum anywhere, metres: each threat is
  /// written where its own field is at least a tail of 0.5 m / max_threats_within_cutoff,
  /// so this is the number of threats times that tail (0.5 m for the most threats a
  /// scenario can hold).
  double threat_tail_bound_m() const noexcept;
  /// Top of the tallest building whose footprint holds the point, or nullopt.
  std::optional<double> building_height_m(double x_m, double y_m) const;

  /// Fuse a threat discovered in flight; touches only the cells it reaches (none on a map
  /// fused where read, whose tiles take it when read), with the values a map built with it
  /// has.
  void add_threat(const Threat& threat);
  /// Declare a no-fly zone in flight.
  void add_no_fly_zone(const NoFlyZone& zone);

  /// Incremented by every run-time change.
  std::uint64_t revision() const noexcept { return revision_; }
  /// Union of the regions changed since the last clear_changes(), if any.
  const std::optional<MapBounds>& changed_region() const noexcept { return changed_; }
  void clear_changes() noexcept { changed_.reset(); }

  const MapSpec& spec() const noexcept { return spec_; }
  /// The ground at every node: on a map that samples it where read, sampled everywhere
  /// first (a whole-map reader: a plot, validate).
  const HeightGrid& ground_grid() const { return lazy_ground_ ? lazy_ground_->everywhere(*ground_) : *ground_; }
  /// The grids' shape (bounds, spacing, node counts), sampling nothing: on a map that
  /// samples its ground where read, its nodes are not the ground's.
  const HeightGrid& grid_shape() const noexcept { return *ground_; }
  /// The low envelope of the ground (MapQuery::low_ground_height_m) at every node: on a map
  /// that samples it where read, sampled everywhere first. Built whole, it may be the same
  /// grid object as ground_grid() (where the two agree at every node); sampled where read,
  /// never.
  const HeightGrid& low_ground_grid() const {
    return lazy_low_ground_ != nullptr ? lazy_low_ground_->everywhere(*ground_) : *low_ground_;
  }
  /// The threat field at every node: on a map fused where read, filled everywhere first.
  const HeightGrid& threat_grid_everywhere() const;
  /// max(ground, threat field) at every node (buildings are added exactly at query time):
  /// on a map fused where read, filled everywhere first (a whole-map reader: a plot).
  const HeightGrid& fused_grid_everywhere() const;
  /// The fused grid, exact at every node and summary block a query over `box` reads.
  const HeightGrid& fused_grid_over(const MapBounds& box) const;
  /// Tiles of a grid filled where read: so far and in all (for tests and reports).
  struct TileCounts {
    std::size_t filled = 0;
    std::size_t total = 0;
  };
  /// The fused grid's, or nullopt when it is not fused where read (a small map, fused whole).
  std::optional<TileCounts> fused_tiles() const;
  /// Tiles of the ground sampled so far and in all, or nullopt when it was sampled whole (a
  /// small map, a raster's); and of the floor, or nullopt when it was dilated whole.
  std::optional<TileCounts> ground_tiles() const;
  std::optional<TileCounts> floor_tiles() const;
  /// The fused grid dilated by the lateral margin (the configuration-space floor without
  /// buildings). Queries dilate it where they read (LazyDilatedGrid); this dilates the rest.
  const HeightGrid& floor_grid() const { return floor_.everywhere(floor_field()); }
  /// The floor grid, exact at the nodes of node_range(box) and the blocks over them; the
  /// rest may not be dilated yet (LazyDilatedGrid::over).
  const HeightGrid& floor_grid_over(const MapBounds& box) const { return floor_.over(floor_field(), box); }
  /// At or above every node of floor_grid() in node_range(box), dilating nothing: the
  /// largest fused node within the dilation's reach of the box (a dilated node is the
  /// highest bilinear value within the margin, so a node value of the cells there);
  /// +inf when a NaN node is there.
  double floor_node_upper_bound_m(const MapBounds& box) const;
  /// Whether the floor has been dilated everywhere (for tests and reports).
  bool floor_dilated_everywhere() const noexcept { return floor_.dilated_everywhere(); }

 private:
  struct WithoutFloor {};
  /// `other` at another margin, sharing its grids, with no floor and no building index yet
  /// (with_lateral_margin builds both for the margin: a floor not yet dilated everywhere,
  /// the flight's after a pop-up, would otherwise be copied whole only to be replaced).
  /// Every member that is neither the floor nor the building index is copied here.
  EquivalentDigitalMap(const EquivalentDigitalMap& other, double lateral_margin_m, WithoutFloor);

  void build_ground(const TerrainSource& ground);
  /// The ground and its low envelope sampled where read (a large analytic map), then
  /// fuse_layers().
  void sample_ground_where_read(const AnalyticTerrain& terrain);
  /// Threats, the fused and dilated grids and the building index, once ground_ is set.
  void fuse_layers();
  /// Adds the threat's bounding node values (ThreatNodeBounds) to the threat grid over the
  /// box where its field is at least the tail, and the fused grid; returns the box of the
  /// nodes whose fused value it changed, if any.
  /// On a map fused where read, the threat is listed instead, and the box is its window's
  /// (every node it may change; its callers need no more).
  std::optional<MapBounds> fuse_threat_into_grid(const Threat& threat);
  /// The floor after a threat raised the fused grid in `raised`: forgotten there (and its
  /// summary made good), as add_threat and with_lateral_margin need.
  void refresh_after_raise(const std::optional<MapBounds>& raised);
  /// The floor's field: the fused grid, or on a map fused where read the grid's shape (the
  /// floor reads the layer's tiles itself, LazyDilatedGrid's source).
  const HeightGrid& floor_field() const noexcept { return *fused_; }
  /// The fused grid over what a piece's query reads, or at a point's cell.
  const HeightGrid& fused_over(const PathPiece& piece) const;
  const HeightGrid& fused_at_point(double x_m, double y_m) const;
  /// A threat found at run time: added to the spec, fused and marked changed (at this
  /// map's margin); returns what fuse_threat_into_grid does. The floor is the caller's.
  std::optional<MapBounds> record_threat(const Threat& threat);
  void index_buildings();
  /// A new revision, with box added to the region changed since clear_changes().
  void mark_changed(const MapBounds& box);
  /// Buckets covered by a box, clamped to the index.
  void bucket_span(const MapBounds& box, std::size_t& c0, std::size_t& c1, std::size_t& r0,
                   std::size_t& r1) const noexcept;
  /// Largest (surface - z) along a piece for a height grid and buildings grown by margin_m.
  PieceExtremum max_excess(const PathPiece& piece, const PieceQuery& query, const HeightGrid& grid,
                           double margin_m) const;
  /// h raised to the roof of every building within the margin of p that is above it and
  /// that counts(roof height) admits (the shortfall query skips roofs that cannot matter).
  template <class Counts>
  double with_roofs_near(const Vec2& p, double h, Counts counts) const;
  /// Calls f(id) once for every building whose grown box meets `box`, until f returns true.
  template <class F>
  void for_buildings_near(const MapBounds& box, F&& f) const;
  /// for_buildings_near of the point's box, faster.
  template <class F>
  void for_buildings_at(const Vec2& p, F&& f) const;

  // (A member added here is copied by the WithoutFloor constructor too, unless it is the
  // floor's or the building index's.)
  MapSpec spec_;
  double margin_m_ = 0.0;
  // The grids are shared with the copies of this map (a flight's, a judge's) until one of
  // them changes a grid: a copy costs no memory until a threat is fused into it, and the
  // ground, which nothing changes, is held once however many copies there are (both its
  // envelopes; over a raster on this grid, once with the raster). The fused layer is the
  // ground grid itself until a threat tops the ground somewhere.
  // Held through const: writes go through writable() alone, so no read in a const call can
  // touch a grid another map shares (a non-const at() marks the block summary stale).
  std::shared_ptr<const HeightGrid> ground_;
  std::shared_ptr<const HeightGrid> low_ground_;  ///< the low envelope; ground_ where they agree
  /// The raster's low envelope filled where read (GridTerrain::lazy_low_grid), instead of
  /// low_ground_; owned by spec_.elevation.
  const LazyDilatedGrid* lazy_low_ground_ = nullptr;
  /// The ground sampled where read (ground_ is then only the shape, its nodes untouched
  /// zeros), and the low envelope likewise (lazy_low_ground_ points to it); null otherwise.
  /// Shared by the copies, which fill the same tiles.
  std::shared_ptr<const LazyDilatedGrid> lazy_ground_;
  std::shared_ptr<const LazyDilatedGrid> lazy_low_owned_;
  std::shared_ptr<const HeightGrid> threat_field_;  ///< null when fused where read
  std::shared_ptr<const HeightGrid> fused_;         ///< the ground when fused where read
  /// The threats fused where read (a large map), shared with the copies holding the same
  /// threats; null on a map fused whole.
  std::shared_ptr<const LazyFusedLayer> layer_;
  LazyDilatedGrid floor_;  ///< of *fused_, or of layer_'s fused tiles
  // Buildings bucketed by their footprint boxes grown by the margin (CSR layout), so a
  // query looks at a few.
  double buckets_per_m_ = 1.0;
  std::size_t bucket_columns_ = 0;
  std::size_t bucket_rows_ = 0;
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint32_t> bucket_items_;
  std::vector<MapBounds> building_boxes_;                                   ///< grown by the margin
  std::vector<std::pair<std::size_t, std::size_t>> building_first_bucket_;  ///< column, row
  std::uint64_t revision_ = 0;
  std::optional<MapBounds> changed_;
};

}  // namespace uavplan
