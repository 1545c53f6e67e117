#pragma once
#include <optional>
#include <string>
#include <vector>

#include "uavplan/map/terrain_source.hpp"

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
  /// Eq. 8 alone, metres (0 when the scenario has no base terrain).
  double base_height_m(double x_m, double y_m) const;
  /// Eq. 9 alone, metres. Each peak's exp(-u^2 - v^2) is taken as exp(-u^2) exp(-v^2),
  /// which lets sample_nodes compute each factor once per column or row.
  double peaks_height_m(double x_m, double y_m) const;

 private:
  /// Each layer's upper node bounds (eq. 8's, 0 without a base; eq. 9's sum), one node row
  /// at a time in order: emit(j, z1_row, z2_row). The grid holds eq. 9's sum meanwhile;
  /// emit may write node rows up to j (the bounds read rows j and j + 1 before it).
  template <class Emit>
  void bound_layers(HeightGrid& grid, Emit&& emit) const;

  std::optional<BaseTerrain> base_;
  std::vector<Peak> peaks_;
  double unit_m_;
};

}  // namespace uavplan
