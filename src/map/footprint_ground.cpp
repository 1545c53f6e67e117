#include "uavplan/map/footprint_ground.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "uavplan/map/polygon.hpp"
#include "uavplan/map/terrain_source.hpp"

namespace uavplan {

namespace {

/// The grid lines along one axis that a closed interval [lo, hi] covers, every stride-th
/// one: line index first + m * stride for m in [0, count).
struct GridLines {
  double origin_m, spacing_m, first, stride, count;

  double at(double m) const { return origin_m + (first + m * stride) * spacing_m; }

  /// The m of the lines within [lo, hi] (lo <= hi), as [m0, m1]; empty when m0 > m1.
  std::pair<double, double> within(double lo, double hi) const {
    const double m0 = std::max(0.0, std::ceil(((lo - origin_m) / spacing_m - first) / stride));
    const double m1 = std::min(count - 1.0, std::floor(((hi - origin_m) / spacing_m - first) / stride));
    return {m0, m1};
  }
};

GridLines lines_over(double lo, double hi, double origin_m, double spacing_m) {
  const double first = std::ceil((lo - origin_m) / spacing_m);
  const double last = std::floor((hi - origin_m) / spacing_m);
  return {origin_m, spacing_m, first, 1.0, std::max(0.0, last - first + 1.0)};
}

}  // namespace

FootprintGround highest_ground_under(std::span<const Vec2> footprint, const TerrainSource& ground,
                                     const MapBounds& grid_bounds, double spacing_m) {
  FootprintGround best{-std::numeric_limits<double>::infinity(), Vec2::Zero()};
  const auto sample = [&](double x, double y) {
    const double h = ground.height_m(x, y);
    if (h > best.height_m) best = {h, Vec2(x, y)};
  };
  for (const Vec2& v : footprint) sample(v.x(), v.y());

  const MapBounds box = polygon_bounds(footprint);
  const MapBounds& g = grid_bounds;
  const double x0 = std::max(box.x_min_m, g.x_min_m), x1 = std::min(box.x_max_m, g.x_max_m);
  const double y0 = std::max(box.y_min_m, g.y_min_m), y1 = std::min(box.y_max_m, g.y_max_m);
  if (!(x0 <= x1 && y0 <= y1)) return best;  // outside the grid: the vertices are all there is
  GridLines columns = lines_over(x0, x1, g.x_min_m, spacing_m);
  GridLines rows = lines_over(y0, y1, g.y_min_m, spacing_m);
  while (std::ceil(columns.count / columns.stride) * std::ceil(rows.count / rows.stride) > max_footprint_grid_samples) {
    columns.stride *= 2.0;
    rows.stride *= 2.0;
  }
  columns.count = std::ceil(columns.count / columns.stride);
  rows.count = std::ceil(rows.count / rows.stride);

  const std::size_t n = footprint.size();
  // Where the edges cross the grid lines: a ridge under an edge shows between vertices.
  for (std::size_t e = 0; e < n; ++e) {
    const Vec2& a = footprint[e];
    const Vec2& b = footprint[(e + 1) % n];
    if (a.x() != b.x()) {
      const auto [m0, m1] = columns.within(std::max(std::min(a.x(), b.x()), x0), std::min(std::max(a.x(), b.x()), x1));
      for (double m = m0; m <= m1; ++m) {
        const double x = columns.at(m);
        const double y = a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
        if (y >= g.y_min_m && y <= g.y_max_m) sample(x, y);
      }
    }
    if (a.y() != b.y()) {
      const auto [m0, m1] = rows.within(std::max(std::min(a.y(), b.y()), y0), std::min(std::max(a.y(), b.y()), y1));
      for (double m = m0; m <= m1; ++m) {
        const double y = rows.at(m);
        const double x = a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        if (x >= g.x_min_m && x <= g.x_max_m) sample(x, y);
      }
    }
  }
  // The nodes inside, row by row: the spans between pairs of edge crossings of the row
  // (the even-odd rule of point_in_polygon), so a row costs its edges, not edges x nodes.
  std::vector<double> crossings;
  for (double r = 0; r < rows.count; ++r) {
    const double y = rows.at(r);
    crossings.clear();
    for (std::size_t e = 0; e < n; ++e) {
      const Vec2& a = footprint[e];
      const Vec2& b = footprint[(e + 1) % n];
      if ((a.y() > y) != (b.y() > y)) crossings.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const auto [m0, m1] = columns.within(std::max(crossings[k], x0), std::min(crossings[k + 1], x1));
      for (double m = m0; m <= m1; ++m) sample(columns.at(m), y);
    }
  }
  return best;
}

}  // namespace uavplan
