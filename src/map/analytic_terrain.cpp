#include "uavplan/map/analytic_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "uavplan/map/height_grid.hpp"

namespace uavplan {

namespace {

// The parts of eq. 8 that depend on x or y alone, and the sum. height_m and sample_nodes
// both go through these, so a node's value is the same bit for bit either way.
struct BaseColumn {
  double x, sin_x;
};
struct BaseRow {
  double y, sin_y_a, cos_y;
};

BaseColumn base_column(const BaseTerrain&, double x) { return {x, std::sin(x)}; }
BaseRow base_row(const BaseTerrain& t, double y) { return {y, std::sin(y + t.a), std::cos(y)}; }

double base_value(const BaseTerrain& t, const BaseColumn& c, const BaseRow& r) {
  const double radius = std::sqrt(c.x * c.x + r.y * r.y);
  const double z1 = r.sin_y_a + t.b * c.sin_x + t.c * std::cos(t.d * radius) + t.e * r.cos_y +
                    t.f * std::sin(t.g * radius);
  return t.scale_m * (z1 + t.offset);
}

double peak_factor(double offset_m, double decay_m) {
  const double u = offset_m / decay_m;
  return std::exp(-u * u);
}

}  // namespace

void TerrainSource::sample_nodes(HeightGrid& grid) const {
  for (std::size_t j = 0; j < grid.rows(); ++j) {
    for (std::size_t i = 0; i < grid.columns(); ++i) grid.at(i, j) = height_m(grid.node_x_m(i), grid.node_y_m(j));
  }
}

AnalyticTerrain::AnalyticTerrain(std::optional<BaseTerrain> base, std::vector<Peak> peaks,
                                 double horizontal_unit_m)
    : base_(std::move(base)), peaks_(std::move(peaks)), unit_m_(horizontal_unit_m) {}

double AnalyticTerrain::base_height_m(double x_m, double y_m) const {
  if (!base_) return 0.0;
  return base_value(*base_, base_column(*base_, x_m / unit_m_), base_row(*base_, y_m / unit_m_));
}

double AnalyticTerrain::peaks_height_m(double x_m, double y_m) const {
  double z2 = 0.0;
  for (const Peak& p : peaks_) {
    z2 += p.height_m * (peak_factor(x_m - p.x_m, p.x_decay_m) * peak_factor(y_m - p.y_m, p.y_decay_m));
  }
  return z2;
}

double AnalyticTerrain::height_m(double x_m, double y_m) const {
  return std::max(base_height_m(x_m, y_m), peaks_height_m(x_m, y_m));
}

void AnalyticTerrain::sample_nodes(HeightGrid& grid) const {
  const std::size_t nx = grid.columns(), ny = grid.rows(), np = peaks_.size();
  // Per peak, its factor at every column and at every row.
  std::vector<double> fx(np * nx), fy(np * ny);
  std::vector<BaseColumn> columns;
  for (std::size_t i = 0; i < nx; ++i) {
    const double x_m = grid.node_x_m(i);
    for (std::size_t k = 0; k < np; ++k) fx[k * nx + i] = peak_factor(x_m - peaks_[k].x_m, peaks_[k].x_decay_m);
    if (base_) columns.push_back(base_column(*base_, x_m / unit_m_));
  }
  for (std::size_t j = 0; j < ny; ++j) {
    const double y_m = grid.node_y_m(j);
    for (std::size_t k = 0; k < np; ++k) fy[k * ny + j] = peak_factor(y_m - peaks_[k].y_m, peaks_[k].y_decay_m);
  }
  for (std::size_t j = 0; j < ny; ++j) {
    const BaseRow row = base_ ? base_row(*base_, grid.node_y_m(j) / unit_m_) : BaseRow{};
    for (std::size_t i = 0; i < nx; ++i) {
      double z2 = 0.0;
      for (std::size_t k = 0; k < np; ++k) z2 += peaks_[k].height_m * (fx[k * nx + i] * fy[k * ny + j]);
      const double z1 = base_ ? base_value(*base_, columns[i], row) : 0.0;
      grid.at(i, j) = std::max(z1, z2);
    }
  }
}

}  // namespace uavplan
