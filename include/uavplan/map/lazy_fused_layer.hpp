#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/map/height_grid.hpp"
#include "uavplan/map/lazy_dilated_grid.hpp"
#include "uavplan/map/threat.hpp"
#include "uavplan/map/threat_node_bounds.hpp"

namespace uavplan {

/// The threat field of eq. 11 and the fused layer of eq. 12 (its maximum with the ground)
/// of a large map, filled a tile at a time where a query first reads (LazyDilatedGrid with
/// a TileFiller), instead of over every node a threat reaches when it is recorded: a
/// pop-up radar with n = 1 reaches all 45 million nodes of real-finland, and the flight,
/// its judge and its contingency map each fused it whole (docs/real-terrain.md, "Large
/// areas"). A node holds the value the eager fusion gives it, bit for bit: the threats'
/// bounding node values (ThreatNodeBounds, over each threat's whole window) summed in the
/// order the threats were recorded, then the maximum with the ground wherever a threat's
/// window holds the node (the ground itself elsewhere).
///
/// Immutable but for its tiles, which reads fill under the lazy grids' locks, so maps share
/// a layer while they hold the same threats; the layer with one more threat is shared too
/// while it lives (with_threat): the flight's map and the judge's, which both record the
/// same pop-up into copies of the planning map, fill one layer.
class LazyFusedLayer {
 public:
  /// A threat and the nodes it is written over (the eager fusion's window).
  struct Recorded {
    Threat threat;
    ThreatNodeBounds::Window window;
  };

  /// `ground` holds the ground's nodes, or only its shape when `lazy_ground` samples them
  /// where read (a large analytic map's, AnalyticGroundFiller).
  LazyFusedLayer(std::shared_ptr<const HeightGrid> ground, double horizontal_unit_m, std::vector<Recorded> threats = {},
                 std::shared_ptr<const LazyDilatedGrid> lazy_ground = nullptr);
  LazyFusedLayer(const LazyFusedLayer&) = delete;
  LazyFusedLayer& operator=(const LazyFusedLayer&) = delete;

  /// This layer with one more threat, nothing filled yet; the same object for every caller
  /// that adds an equal threat to this layer while one of them holds it.
  std::shared_ptr<const LazyFusedLayer> with_threat(const Threat& threat, const ThreatNodeBounds::Window& window) const;

  std::size_t threat_count() const noexcept { return sources_->threats.size(); }

  /// The fused grid, exact at every node (and summary block) a query over `box` reads, as
  /// LazyDilatedGrid::over; the ground itself while there is no threat.
  const HeightGrid& fused_over(const MapBounds& box) const {
    return fused_ ? fused_->over(sources_->shape(), box) : sources_->ground_over(box);
  }
  const HeightGrid& fused_over(const PathPiece& piece) const {
    if (fused_) return fused_->over(sources_->shape(), piece);
    return sources_->lazy_ground ? sources_->lazy_ground->over(sources_->shape(), piece) : *sources_->ground;
  }
  const HeightGrid& fused_at_point(double x_m, double y_m) const {
    if (fused_) return fused_->at_point(sources_->shape(), x_m, y_m);
    return sources_->lazy_ground ? sources_->lazy_ground->at_point(sources_->shape(), x_m, y_m) : *sources_->ground;
  }
  /// The fused grid filled everywhere (a whole-map reader: a plot, validate).
  const HeightGrid& fused_everywhere() const {
    if (fused_) return fused_->everywhere(sources_->shape());
    return sources_->lazy_ground ? sources_->lazy_ground->everywhere(sources_->shape()) : *sources_->ground;
  }
  /// The threat field, likewise (zeros while there is no threat).
  const HeightGrid& threat_at_point(double x_m, double y_m) const {
    return threat_grid().at_point(sources_->shape(), x_m, y_m);
  }
  const HeightGrid& threat_everywhere() const { return threat_grid().everywhere(sources_->shape()); }

  /// The fused grid as a floor dilated where it is read takes it (LazyDilatedGrid's
  /// source): while there is no threat the ground sampled where read, or null when the
  /// ground is whole (it is then the floor's field itself).
  std::shared_ptr<const LazyDilatedGrid> fused_source() const { return fused_ ? fused_ : sources_->lazy_ground; }
  /// Fused tiles filled so far and in all (0 and 0 while the fused grid is the ground).
  std::size_t fused_tiles_filled() const { return fused_ ? fused_->tiles_filled() : 0; }
  std::size_t fused_tile_count() const noexcept { return fused_ ? fused_->tile_count() : 0; }

 private:
  /// What the tiles are filled from, shared by the fillers.
  struct Sources {
    std::shared_ptr<const HeightGrid> ground;  ///< the nodes, or the shape alone when lazy_ground is set
    std::shared_ptr<const LazyDilatedGrid> lazy_ground;
    double unit_m = 1000.0;
    std::vector<Recorded> threats;
    const HeightGrid& shape() const noexcept { return *ground; }
    /// The ground, exact at every node a query over `box` reads.
    const HeightGrid& ground_over(const MapBounds& box) const {
      return lazy_ground ? lazy_ground->over(*ground, box) : *ground;
    }
    /// Nodes [i0, i1] x [j0, j1] of the threat field, row by row, into `sum`; `written`
    /// marks those some threat's window holds.
    void sum_threats(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, std::vector<double>& sum,
                     std::vector<unsigned char>& written) const;
  };
  class ThreatFiller;
  class FusedFiller;

  /// The threat field's lazy grid, made at its first read: most maps never read it (a
  /// point refusal, an export), and its block summary alone is a 64th of a grid.
  const LazyDilatedGrid& threat_grid() const;

  std::shared_ptr<const Sources> sources_;
  mutable std::once_flag threat_made_;
  mutable std::unique_ptr<LazyDilatedGrid> threat_;
  std::shared_ptr<LazyDilatedGrid> fused_;  ///< null while there is no threat
  // The layers made from this one by with_threat, while they live.
  mutable std::mutex next_lock_;
  mutable std::vector<std::pair<Threat, std::weak_ptr<const LazyFusedLayer>>> next_;
};

}  // namespace uavplan
