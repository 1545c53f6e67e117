#pragma once
#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace uavplan {

// Grid node values whose bilinear interpolant bounds an analytic field from above on every
// cell (docs/architecture.md, "The equivalent digital map"). For each cell C a raise
// E(C) >= 0 is found such that the interpolant of f(corner) + E(C) is >= f on C; each node
// then takes f(node) plus the largest raise of the (up to four) cells it is a corner of, so
// every corner of every cell is raised by at least that cell's E and, the interpolant
// being monotone in its node values, bounds f there.

/// The error bound of tensor-product linear interpolation on a square cell of side
/// spacing_m: |f - I f| <= h^2/8 (max_C |f_xx| + max_C |f_yy|), second derivatives in
/// metres of height per square metre. It holds because I = I_x I_y:
/// f - I_x I_y f = (f - I_x f) + I_x (f - I_y f), the first term is the 1D error along x
/// (at most h^2/8 max|f_xx|), and I_x of the second is a convex blend of its values on the
/// cell's two vertical edges, each at most h^2/8 max|f_yy|. The mixed derivative does not
/// appear: bilinear interpolation reproduces x y exactly.
constexpr double interpolation_error_bound_m(double spacing_m, double max_fxx, double max_fyy) noexcept {
  return spacing_m * spacing_m / 8.0 * (max_fxx + max_fyy);
}

/// Node raises from cell raises, one row of nodes at a time, over a window of cells_x x
/// cells_y cells ((cells_x + 1) x (cells_y + 1) nodes). For node rows j = 0 .. cells_y in
/// turn: fill cells() with the raises of cell row j (when j < cells_y), then node_row()
/// gives each node of row j the largest raise of the window's cells it is a corner of
/// (0 for none). Two rows of storage, allocated once.
class CellRaiseRows {
 public:
  CellRaiseRows(std::size_t cells_x, std::size_t cells_y)
      : cells_y_(cells_y),
        cells_(cells_x, 0.0),
        below_(cells_x + 1, 0.0),
        here_(cells_x + 1, 0.0),
        out_(cells_x + 1, 0.0) {}

  /// The raises of the current cell row, to be written before node_row().
  std::span<double> cells() noexcept { return cells_; }

  /// Node row `row`'s raises; rows must come in order from 0.
  std::span<const double> node_row(std::size_t row) noexcept {
    const std::size_t n = cells_.size();
    if (row < cells_y_) {
      // Along the row: a node is a corner of the cells on its left and right.
      for (std::size_t i = 0; i <= n; ++i) {
        const double left = i > 0 ? known(cells_[i - 1]) : 0.0;
        const double right = i < n ? known(cells_[i]) : 0.0;
        here_[i] = std::max(left, right);
      }
    } else {
      std::fill(here_.begin(), here_.end(), 0.0);
    }
    // Across rows: and of the cells below it (the previous row) and above it (this one).
    for (std::size_t i = 0; i <= n; ++i) out_[i] = std::max(below_[i], here_[i]);
    below_.swap(here_);
    return out_;
  }

 private:
  // A raise that could not be computed (NaN from an overflowing feature) is unbounded:
  // std::max would drop it, and the node would read low.
  static double known(double raise) noexcept {
    return raise == raise ? raise : std::numeric_limits<double>::infinity();
  }

  std::size_t cells_y_;
  std::vector<double> cells_;
  std::vector<double> below_, here_, out_;
};

}  // namespace uavplan
