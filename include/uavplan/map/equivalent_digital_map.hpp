#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/map/map_spec.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {

/// The equivalent digital map of eq. 12: the ground and the threat field sampled once into
/// grids (bilinear between nodes), buildings and no-fly zones kept as exact geometry.
/// Threats and no-fly zones discovered in flight are fused in place: only the grid cells
/// a new threat reaches are touched, and the changed region is tracked for replanners.
class EquivalentDigitalMap final : public MapQuery {
 public:
  /// Largest grid accepted, in nodes per layer (about 0.5 GiB over all layers).
  static constexpr double max_grid_nodes = 2.0e7;

  /// Ground from the spec's analytic layers (eqs. 8-9).
  explicit EquivalentDigitalMap(MapSpec spec);
  /// Ground from any source (a DEM, say); the spec's base terrain and peaks are ignored.
  EquivalentDigitalMap(MapSpec spec, const TerrainSource& ground);

  const MapBounds& bounds() const override { return spec_.bounds; }
  double resolution_m() const override { return spec_.resolution_m; }
  double ground_height_m(double x_m, double y_m) const override;
  double obstacle_height_m(double x_m, double y_m) const override;
  double threat_probability(const Vec3& p) const override;
  const NoFlyZone* no_fly_zone_at(const Vec3& p) const override;

  /// Sum of the threat fields (eq. 11) at a point, metres.
  double threat_height_m(double x_m, double y_m) const;
  /// Top of the tallest building whose footprint holds the point, or nullopt.
  std::optional<double> building_height_m(double x_m, double y_m) const;

  /// Fuse a threat discovered in flight; touches only the cells it reaches.
  void add_threat(const Threat& threat);
  /// Declare a no-fly zone in flight.
  void add_no_fly_zone(const NoFlyZone& zone);

  /// Incremented by every run-time change.
  std::uint64_t revision() const noexcept { return revision_; }
  /// Union of the regions changed since the last clear_changes(), if any.
  const std::optional<MapBounds>& changed_region() const noexcept { return changed_; }
  void clear_changes() noexcept { changed_.reset(); }

  const MapSpec& spec() const noexcept { return spec_; }
  const HeightGrid& ground_grid() const noexcept { return ground_; }
  const HeightGrid& threat_grid() const noexcept { return threat_field_; }
  /// max(ground, threat field) at the nodes; buildings are added exactly at query time.
  const HeightGrid& fused_grid() const noexcept { return fused_; }

 private:
  void build_ground(const TerrainSource& ground);
  void fuse_threat_into_grid(const Threat& threat);
  void index_buildings();
  void mark_changed(const MapBounds& box);

  MapSpec spec_;
  HeightGrid ground_;
  HeightGrid threat_field_;
  HeightGrid fused_;
  // Buildings bucketed on a coarse grid (CSR layout) so a height query looks at a few.
  double bucket_size_m_ = 1.0;
  std::size_t bucket_columns_ = 0;
  std::size_t bucket_rows_ = 0;
  std::vector<std::uint32_t> bucket_start_;
  std::vector<std::uint32_t> bucket_items_;
  std::vector<MapBounds> building_boxes_;
  std::uint64_t revision_ = 0;
  std::optional<MapBounds> changed_;
};

}  // namespace uavplan
