#include "uavplan/map/clearance_floor_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "uavplan/map/polygon.hpp"
#include "uavplan/map/shape_intervals.hpp"

namespace uavplan {

namespace {

/// Whether the ring turns one way only (a repeated closing vertex is allowed). For a
/// convex footprint F the distance to F is a convex function, so its largest value over a
/// box is at one of the box's corners.
bool is_convex(std::span<const Vec2> ring) {
  std::size_t n = ring.size();
  if (n >= 2 && ring.front() == ring.back()) --n;
  if (n < 3) return false;
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e1 = ring[(i + 1) % n] - ring[i];
    const Vec2 e2 = ring[(i + 2) % n] - ring[(i + 1) % n];
    const double cross = e1.x() * e2.y() - e1.y() * e2.x();
    if (cross == 0.0) continue;
    const int s = cross > 0.0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

std::size_t clamp_index(double v, std::size_t count) {
  if (!(v > 0.0)) return 0;
  return std::min(static_cast<std::size_t>(v), count - 1);
}

}  // namespace

void clearance_floor_lower_bounds(const EquivalentDigitalMap& map, double x0_m, double y0_m, double cell_m,
                                  std::size_t columns, std::size_t rows, std::span<double> out, double only_above_m) {
  constexpr double unknown = -std::numeric_limits<double>::infinity();
  if (columns == 0 || rows == 0 || out.size() < columns * rows || !(cell_m > 0.0)) return;
  // The grid's shape without dilating it: a floor dilated where it is read is dilated
  // below only over the cells whose bound can matter.
  const HeightGrid& shape = map.grid_shape();
  const double margin_m = map.lateral_margin_m();
  const double sp = shape.spacing_m();
  const MapBounds& gb = shape.bounds();
  // A floor dilated everywhere is read as it is: the fused nodes' bound would cost more
  // than it saves (and the answers above only_above_m are the same either way).
  const bool thresholded = only_above_m > unknown && !map.floor_dilated_everywhere();
  const HeightGrid* whole = thresholded ? nullptr : &map.floor_grid();
  // A bilinear patch is a convex combination of its four nodes, and outside the grid the
  // height clamps to the edge nodes: the smallest node of every patch a cell meets bounds
  // the floor grid over the cell from below.
  for (std::size_t j = 0; j < rows; ++j) {
    const double y_lo = y0_m + double(j) * cell_m;
    const std::size_t r0 = clamp_index(std::floor((y_lo - gb.y_min_m) / sp), shape.rows());
    const std::size_t r1 = clamp_index(std::ceil((y_lo + cell_m - gb.y_min_m) / sp), shape.rows());
    for (std::size_t i = 0; i < columns; ++i) {
      const double x_lo = x0_m + double(i) * cell_m;
      const std::size_t c0 = clamp_index(std::floor((x_lo - gb.x_min_m) / sp), shape.columns());
      const std::size_t c1 = clamp_index(std::ceil((x_lo + cell_m - gb.x_min_m) / sp), shape.columns());
      const HeightGrid* floor = whole;
      if (thresholded) {
        // Every node read below, as a box (node_range of it holds them all).
        const MapBounds nodes{shape.node_x_m(c0), shape.node_x_m(c1), shape.node_y_m(r0), shape.node_y_m(r1)};
        if (map.floor_node_upper_bound_m(nodes) <= only_above_m) {
          out[j * columns + i] = unknown;
          continue;
        }
        floor = &map.floor_grid_over(nodes);
      }
      const HeightGrid& g = *floor;
      double low = std::numeric_limits<double>::infinity();
      for (std::size_t r = r0; r <= r1; ++r) {
        for (std::size_t c = c0; c <= c1; ++c) low = std::min(low, g.at(c, r));
      }
      // NaN (a broken source) proves nothing.
      out[j * columns + i] = std::isnan(low) ? unknown : low;
    }
  }
  // A building raises the floor to its roof within margin_m of its footprint; it counts
  // only where that holds over a whole cell, which for a convex footprint is checked at
  // the cell's corners. Other footprints are left out (a weaker bound, still a bound).
  // A cell's corners are its neighbours' too: each corner's distance is measured once per
  // building, when a cell first needs it (-1 unknown, 0 beyond the margin, 1 within it).
  std::vector<signed char> within;
  for (const Building& bd : map.spec().buildings) {
    if (!is_convex(bd.footprint)) continue;
    const MapBounds box = polygon_bounds(bd.footprint);
    const auto first = [&](double v, double origin, std::size_t count) {
      return clamp_index(std::floor((v - margin_m - origin) / cell_m), count);
    };
    const std::size_t i0 = first(box.x_min_m, x0_m, columns), i1 = first(box.x_max_m + 2 * margin_m, x0_m, columns);
    const std::size_t j0 = first(box.y_min_m, y0_m, rows), j1 = first(box.y_max_m + 2 * margin_m, y0_m, rows);
    const std::size_t corner_columns = i1 - i0 + 2;
    within.assign(corner_columns * (j1 - j0 + 2), -1);
    const auto corner_within = [&](std::size_t i, std::size_t j) {
      signed char& w = within[(j - j0) * corner_columns + (i - i0)];
      if (w < 0) {
        const Vec2 c(x0_m + double(i) * cell_m, y0_m + double(j) * cell_m);
        w = distance_to_polygon(c, bd.footprint) <= margin_m ? 1 : 0;
      }
      return w == 1;
    };
    for (std::size_t j = j0; j <= j1; ++j) {
      for (std::size_t i = i0; i <= i1; ++i) {
        double& v = out[j * columns + i];
        if (!(bd.height_m > v)) continue;
        const bool covered =
            corner_within(i, j) && corner_within(i + 1, j) && corner_within(i, j + 1) && corner_within(i + 1, j + 1);
        if (covered) v = bd.height_m;
      }
    }
  }
}

}  // namespace uavplan
