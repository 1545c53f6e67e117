#include "uavplan/map/threat_node_bounds.hpp"

#include <algorithm>
#include <cmath>

#include "uavplan/map/height_grid.hpp"

namespace uavplan {

namespace {

/// Offset (formula units) of a node from the centre, and of the point of [a, b] nearest it.
double offset(double node_m, double centre_m, double unit_m) { return (node_m - centre_m) / unit_m; }
double nearest_offset(double a_m, double b_m, double centre_m, double unit_m) {
  return (std::clamp(centre_m, a_m, b_m) - centre_m) / unit_m;
}

}  // namespace

ThreatNodeBounds::ThreatNodeBounds(const Threat& threat, double unit_m, const HeightGrid& grid, const Window& w)
    : threat_(threat), rows_(w.j1 - w.j0 + 1), raises_(w.i1 - w.i0, w.j1 - w.j0) {
  // h^2/8 n / unit^2: times c (or d), |4(n+1)q - 2| and f_max / D_min, a cell's bound.
  curvature_per_field_ = interpolation_error_bound_m(grid.spacing_m(), threat.n / (unit_m * unit_m), 0.0);
  // (c * dx) * dx, as Threat::height_m groups it: a node's field is that of the formula.
  for (std::size_t i = w.i0; i <= w.i1; ++i) {
    const double dx = offset(grid.node_x_m(i), threat.x_m, unit_m);
    node_cx_.push_back(threat.c * dx * dx);
  }
  for (std::size_t j = w.j0; j <= w.j1; ++j) {
    const double dy = offset(grid.node_y_m(j), threat.y_m, unit_m);
    node_dy_.push_back(threat.d * dy * dy);
  }
  for (std::size_t i = w.i0; i < w.i1; ++i) {
    const double near = nearest_offset(grid.node_x_m(i), grid.node_x_m(i + 1), threat.x_m, unit_m);
    cell_cx_.push_back(threat.c * near * near);
    cell_far_cx_.push_back(std::max(node_cx_[i - w.i0], node_cx_[i + 1 - w.i0]));
  }
  for (std::size_t j = w.j0; j < w.j1; ++j) {
    const double near = nearest_offset(grid.node_y_m(j), grid.node_y_m(j + 1), threat.y_m, unit_m);
    cell_dy_.push_back(threat.d * near * near);
    cell_far_dy_.push_back(std::max(node_dy_[j - w.j0], node_dy_[j + 1 - w.j0]));
  }
  here_.resize(node_cx_.size());
  above_.resize(node_cx_.size());
  out_.resize(node_cx_.size());
}

double ThreatNodeBounds::field(double d) const noexcept {
  // pow(v, 1) is v exactly, as in Threat: the common n = 1 skips the call.
  return threat_.alpha / (threat_.n == 1.0 ? d : std::pow(d, threat_.n));
}

void ThreatNodeBounds::field_row(std::size_t row, std::vector<double>& out) const {
  const double b = threat_.b, dy = node_dy_[row];
  for (std::size_t k = 0; k < node_cx_.size(); ++k) out[k] = field(b + node_cx_[k] + dy);
}

std::span<const double> ThreatNodeBounds::next_row() {
  if (row_ == 0) field_row(0, here_);
  const std::size_t cells = cell_cx_.size();
  if (row_ + 1 < rows_) {
    field_row(row_ + 1, above_);
    const std::span<double> raise = raises_.cells();
    const double b = threat_.b, c = threat_.c, d = threat_.d, n = threat_.n, bend = 4.0 * (n + 1.0);
    const double dy = cell_dy_[row_], far_dy = cell_far_dy_[row_];
    // |4(n+1) q - 2| <= 2 while q <= 1/(n+1), that is n c X^2 <= the rest of D: most
    // cells, and then no division.
    auto bends = [&](double far, double rest) { return n * far > rest ? bend * far / (rest + far) - 2.0 : 2.0; };
    for (std::size_t k = 0; k < cells; ++k) {
      const double d_min = b + cell_cx_[k] + dy;
      const double top = field(d_min);
      const double lowest = std::min({here_[k], here_[k + 1], above_[k], above_[k + 1]});
      // q = c X^2 / D grows with |X| and shrinks with |Y|: its largest on the cell is at
      // the farthest X and the nearest Y (and the other way round for d Y^2 / D).
      const double both = c * bends(cell_far_cx_[k], b + dy) + d * bends(far_dy, b + cell_cx_[k]);
      const double by_curvature = curvature_per_field_ * both * top / d_min;
      // Not std::max(0, ..): a NaN (an overflowing field) must reach CellRaiseRows as one.
      const double least = std::min(by_curvature, top - lowest);
      raise[k] = least < 0.0 ? 0.0 : least;
    }
  }
  const std::span<const double> node_raise = raises_.node_row(row_);
  for (std::size_t k = 0; k < out_.size(); ++k) out_[k] = here_[k] + node_raise[k];
  here_.swap(above_);
  ++row_;
  return out_;
}

}  // namespace uavplan
