#include "uavplan/map/threat_grid.hpp"

#include <cmath>
#include <utility>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

ThreatGrid::ThreatGrid(double x_min_m, double y_min_m, double spacing_m, std::size_t columns, std::size_t rows,
                       std::vector<double> values, const std::string& source)
    : x_min_m_(x_min_m),
      y_min_m_(y_min_m),
      spacing_m_(spacing_m),
      columns_(columns),
      rows_(rows),
      last_column_(double(columns) - 1.0),
      last_row_(double(rows) - 1.0),
      values_(std::move(values)) {
  if (columns < 2 || rows < 2) {
    throw InputError(source, "probabilities",
                     "must be a 2D array (rows along y, columns along x) of at least 2 x 2 nodes");
  }
  if (double(columns) * double(rows) > max_nodes) {
    throw InputError(source, "probabilities",
                     "has more nodes than a map layer may (" + std::to_string(static_cast<long long>(max_nodes)) + ")");
  }
  if (values_.size() != columns * rows) {
    throw InputError(source, "probabilities",
                     "holds " + std::to_string(values_.size()) + " values for " + std::to_string(rows) + " x " +
                         std::to_string(columns) + " nodes");
  }
  if (!std::isfinite(x_min_m) || !std::isfinite(y_min_m)) throw InputError(source, "x_min/y_min", "must be finite");
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw InputError(source, "spacing", "must be a positive finite number of metres");
  }
  if (!std::isfinite(x_min_m + last_column_ * spacing_m) || !std::isfinite(y_min_m + last_row_ * spacing_m)) {
    throw InputError(source, "spacing", "puts the grid's far edge beyond any finite coordinate");
  }
  for (std::size_t j = 0; j < rows; ++j) {
    for (std::size_t i = 0; i < columns; ++i) {
      const double p = values_[j * columns + i];
      if (!(p >= 0.0 && p <= 1.0)) {
        throw InputError(source, "probabilities[" + std::to_string(j) + "][" + std::to_string(i) + "]",
                         "must be a probability in [0, 1], got " + (std::isnan(p) ? "NaN" : std::to_string(p)));
      }
    }
  }
}

MapBounds ThreatGrid::bounds() const noexcept {
  return MapBounds{x_min_m_, x_min_m_ + last_column_ * spacing_m_, y_min_m_, y_min_m_ + last_row_ * spacing_m_};
}

}  // namespace uavplan
