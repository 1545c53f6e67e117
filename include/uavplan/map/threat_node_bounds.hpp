#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "uavplan/map/cell_raises.hpp"
#include "uavplan/map/threat.hpp"

namespace uavplan {

class HeightGrid;

/// One threat's field (eq. 10) on a window of a grid's nodes, [i0, i1] x [j0, j1], raised
/// so that the bilinear interpolant of the values is at or above the field on every cell
/// of the window (cell_raises.hpp). The field falls off from its centre, so over a cell its
/// maximum is at the cell's point nearest the centre, D_min = b + c X^2 + d Y^2 there, and
/// the raise of a cell is the smaller of
///  - that maximum less the lowest of the cell's four corners, and
///  - the interpolation error bound with f_XX = alpha n c D^(-n-1) (4 (n+1) q - 2),
///    q = c X^2 / D in [0, 1]: |f_XX| <= alpha n c / D_min^(n+1) max(2, 4 (n+1) q_max - 2)
///    with q_max the largest q on the cell (at most alpha n c (4n + 2) / D_min^(n+1); near
///    the centre, where q is small, a ninth of that for n = 3), likewise f_YY with d,
///    divided by unit^2 for metres.
/// Rows come in order, with storage for a few rows and columns of the window only.
class ThreatNodeBounds {
 public:
  struct Window {
    std::size_t i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  };

  ThreatNodeBounds(const Threat& threat, double horizontal_unit_m, const HeightGrid& grid, const Window& window);

  /// The values of the next node row (rows j0 .. j1 in turn), for nodes i0 .. i1.
  std::span<const double> next_row();

 private:
  double field(double d) const noexcept;
  void field_row(std::size_t row, std::vector<double>& out) const;

  Threat threat_;
  std::size_t rows_ = 0;
  std::size_t row_ = 0;
  double curvature_per_field_ = 0.0;  ///< h^2/8 n / unit^2
  // c X^2 at each node column and at each cell column's point nearest the centre; d Y^2
  // likewise by rows.
  std::vector<double> node_cx_, cell_cx_, node_dy_, cell_dy_;
  std::vector<double> cell_far_cx_, cell_far_dy_;  ///< c X^2, d Y^2 at a cell's farther end
  std::vector<double> here_, above_, out_;         ///< the field at two node rows; the values
  CellRaiseRows raises_;
};

}  // namespace uavplan
