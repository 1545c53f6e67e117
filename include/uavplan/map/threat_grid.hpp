#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "uavplan/core/map_bounds.hpp"

namespace uavplan {

/// A threat-probability layer the user measured or modelled: probabilities in [0, 1] at
/// the nodes of a regular grid (node (i, j) at (x_min_m + i spacing_m, y_min_m + j
/// spacing_m)), bilinear between nodes and 0 outside the grid, independent of altitude
/// like the analytic threats. It enters the map's threat probability as one more threat
/// of eq. 11's product, 1 - (1 - p_grid) prod(1 - p_k); it has no height, so it is a cost
/// (exposure) and never an obstacle (docs/python.md, "A threat grid of your own").
class ThreatGrid {
 public:
  /// Largest grid accepted, in nodes (the map's own limit per layer).
  static constexpr double max_nodes = 2.0e7;

  /// `values` row by row (rows along y, columns along x: values[j * columns + i]).
  /// InputError(source, field, reason) for fewer than 2 x 2 nodes, a spacing that is not a
  /// positive finite number, a non-finite origin, or a value that is NaN or outside [0, 1]
  /// (field "probabilities[j][i]").
  ThreatGrid(double x_min_m, double y_min_m, double spacing_m, std::size_t columns, std::size_t rows,
             std::vector<double> values, const std::string& source = "<threat grid>");

  /// The probability at a point: bilinear between the four nodes around it, 0 outside
  /// the grid's nodes (a NaN coordinate is outside).
  double probability(double x_m, double y_m) const noexcept {
    const double u = (x_m - x_min_m_) / spacing_m_;
    const double v = (y_m - y_min_m_) / spacing_m_;
    if (!(u >= 0.0 && v >= 0.0 && u <= last_column_ && v <= last_row_)) return 0.0;
    // The last node's row and column belong to the cell before them.
    const auto i = static_cast<std::size_t>(u < last_column_ ? u : last_column_ - 1.0);
    const auto j = static_cast<std::size_t>(v < last_row_ ? v : last_row_ - 1.0);
    const double fu = u - double(i);
    const double fv = v - double(j);
    const double* row = values_.data() + j * columns_ + i;
    const double bottom = row[0] + fu * (row[1] - row[0]);
    const double top = row[columns_] + fu * (row[columns_ + 1] - row[columns_]);
    return bottom + fv * (top - bottom);
  }

  /// The box of the grid's nodes, metres.
  MapBounds bounds() const noexcept;
  double x_min_m() const noexcept { return x_min_m_; }
  double y_min_m() const noexcept { return y_min_m_; }
  double spacing_m() const noexcept { return spacing_m_; }
  std::size_t columns() const noexcept { return columns_; }
  std::size_t rows() const noexcept { return rows_; }
  double at(std::size_t i, std::size_t j) const noexcept { return values_[j * columns_ + i]; }

 private:
  double x_min_m_;
  double y_min_m_;
  double spacing_m_;
  std::size_t columns_;
  std::size_t rows_;
  double last_column_;  ///< columns - 1, as the coordinate of the last node
  double last_row_;
  std::vector<double> values_;
};

}  // namespace uavplan
