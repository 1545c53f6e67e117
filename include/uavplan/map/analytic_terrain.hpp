#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "uavplan/map/terrain_source.hpp"
#include "uavplan/map/tile_filler.hpp"

namespace uavplan {

/// Eq. 8 coefficients and the affine scaling to metres: z1_m = scale_m * (z1 + offset).
/// The formula's x, y are in formula units (local metres / horizontal_unit_m).
struct BaseTerrain {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0, e = 0.0, f = 0.0, g = 0.0;
  double scale_m = 1.0;
  double offset = 0.0;

  friend bool operator==(const BaseTerrain&, const BaseTerrain&) = default;
};

/// One natural peak of eq. 9: centre and attenuations in metres, height in metres.
struct Peak {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double height_m = 0.0;
  double x_decay_m = 1.0;
  double y_decay_m = 1.0;

  friend bool operator==(const Peak&, const Peak&) = default;
};

/// Ground from eqs. 8 and 9: max(z1, z2) (the peaks' sum is one layer, eq. 9).
class AnalyticTerrain final : public TerrainSource {
 public:
  AnalyticTerrain(std::optional<BaseTerrain> base, std::vector<Peak> peaks, double horizontal_unit_m);

  /// The formula itself (eqs. 8-9), exact at every point.
  double height_m(double x_m, double y_m) const override;
  /// Node values whose bilinear interpolant is at or above height_m everywhere in every
  /// cell (cell_raises.hpp): eq. 8 plus its interpolation error bound (from the
  /// coefficients; near the origin, where its f sin(g rho) term is a cone, from the cone's
  /// maximum over the cell), eq. 9's sum plus, per cell, the smaller of the sum of each
  /// peak's least bound (its curvature bound, or its maximum over the cell less its lowest
  /// corner) and the sum of the peaks' maxima less the sum's lowest corner; then their max.
  /// A peak narrower than a cell, or a crest between nodes, is held at its height.
  /// The formula's terms in x or y alone, and the peaks' cell bounds, are computed once
  /// per column or row: each node costs two trigonometric calls and a square root, and
  /// each cell a few multiplications a peak.
  void sample_nodes(HeightGrid& grid) const override;
  /// Node values whose bilinear interpolant is at or below height_m everywhere in every
  /// cell: each layer lowered by the same cell bounds (those of the layer negated), then
  /// their max node by node, lowered again where the layers' order changes between a
  /// cell's corners by the smaller of their largest leads over each other there
  /// (LowLayerMerge in the source). Costs what sample_nodes does, and three rows.
  void sample_low_nodes(HeightGrid& grid) const override;

  /// Nodes [i0, i1] x [j0, j1] of a grid.
  struct NodeWindow {
    std::size_t i0, i1, j0, j1;
  };
  /// The nodes of `tile` exactly as sample_nodes of the whole grid gives them, bit for bit,
  /// written into `out` (a grid of the map's shape) with HeightGrid::set_keeping_summary:
  /// a node's value reads only the nodes a ring round it (the cells it is a corner of), so
  /// the tile grown by a ring is bounded as the whole grid is, and its ring dropped.
  void sample_nodes_in(const NodeWindow& tile, HeightGrid& out) const;
  /// The same for sample_low_nodes, from the tile grown by two rings (the merge of the
  /// layers reads the bounds of its cells' corners).
  void sample_low_nodes_in(const NodeWindow& tile, HeightGrid& out) const;
  /// Eq. 8 alone, metres (0 when the scenario has no base terrain).
  double base_height_m(double x_m, double y_m) const;
  /// Eq. 9 alone, metres. Each peak's exp(-u^2 - v^2) is taken as exp(-u^2) exp(-v^2),
  /// which lets sample_nodes compute each factor once per column or row.
  double peaks_height_m(double x_m, double y_m) const;

 private:
  /// Each layer's upper node bounds (eq. 8's, 0 without a base; eq. 9's sum), one node row
  /// at a time in order: emit(j, z1_row, z2_row). The grid holds eq. 9's sum meanwhile;
  /// emit may write node rows up to j (the bounds read rows j and j + 1 before it).
  /// Over the nodes of window `w` of a grid shaped like `shape`; z2(i, j) is where eq. 9's
  /// sum of window node (i, j) is kept (counted from the window's first node), and rows
  /// come to emit numbered as the grid's, holding the window's columns.
  template <class Z2, class Emit>
  void bound_layers(const HeightGrid& shape, const NodeWindow& w, Z2&& z2, Emit&& emit) const;
  static NodeWindow whole(const HeightGrid& grid);
  /// `w` with `by` rings of nodes more, clamped to the grid.
  static NodeWindow grown(const HeightGrid& shape, const NodeWindow& w, std::size_t by);
  /// The same terrain with both layers negated (their low envelopes are minus these bounds).
  AnalyticTerrain negated_layers() const;

  std::optional<BaseTerrain> base_;
  std::vector<Peak> peaks_;
  double unit_m_;
};

/// The ground of a large map sampled a tile at a time where a query first reads it
/// (LazyDilatedGrid with this filler): the nodes sample_nodes (or sample_low_nodes) of the
/// whole grid gives, bit for bit, so that a map of 10^9 nodes holds only the tiles its
/// search and flight read (docs/performance.md, "Scaling").
class AnalyticGroundFiller final : public TileFiller {
 public:
  enum class Envelope { ground, low };
  AnalyticGroundFiller(AnalyticTerrain terrain, Envelope envelope);
  void fill(std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1, HeightGrid& out) const override;

 private:
  AnalyticTerrain terrain_;
  Envelope envelope_;
};

}  // namespace uavplan
