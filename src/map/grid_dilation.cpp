#include "uavplan/map/grid_dilation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace uavplan {

namespace {

/// The polygon around the origin: edge k is tangent to the circle of radius r at angle
/// 2 pi k / sides, so its vertices sit at r / cos(pi / sides), half a step either side.
struct DilationPolygon {
  std::array<Vec2, dilation_polygon_sides> vertex;
  std::array<Vec2, dilation_polygon_sides> normal;
  double apothem_m = 0.0;
  double circumradius_m = 0.0;

  explicit DilationPolygon(double r) : apothem_m(r) {
    const double half = std::numbers::pi / dilation_polygon_sides;
    circumradius_m = r / std::cos(half);
    for (int k = 0; k < dilation_polygon_sides; ++k) {
      const double t = 2.0 * half * k;
      normal[k] = Vec2(std::cos(t), std::sin(t));
      vertex[k] = circumradius_m * Vec2(std::cos(t - half), std::sin(t - half));
    }
  }
  bool contains(const Vec2& q) const noexcept {
    for (const Vec2& n : normal) {
      if (q.dot(n) > apothem_m) return false;
    }
    return true;
  }
};

/// The polygon round a node cut into pieces that each lie in one grid cell, with that
/// cell's offset from the node and the piece in the cell's own coordinates (fx, fy in
/// [0, 1]), and the nodes inside the polygon: the same for every node of a grid, so it is
/// built once. Along each piece the cell's bilinear patch is a quadratic.
struct DilationStencil {
  struct Piece {
    Vec2 a, b;     ///< cell coordinates
    long di, dj;   ///< the cell is (i + di, j + dj)
  };
  std::vector<Piece> pieces;  ///< grouped by cell
  /// Pieces [first, first + count) lie in cell (i + di, j + dj).
  struct Cell {
    long di, dj;
    std::size_t first, count;
  };
  std::vector<Cell> cells;
  std::vector<std::pair<long, long>> inside;
  long reach = 0;  ///< every cell and node used is within this many of the node

  DilationStencil(const DilationPolygon& poly, double spacing) {
    const double s = spacing;
    for (int k = 0; k < dilation_polygon_sides; ++k) {
      const Vec2 a = poly.vertex[k];
      const Vec2 b = poly.vertex[(k + 1) % dilation_polygon_sides];
      std::vector<double> cuts{0.0, 1.0};
      for (int axis = 0; axis < 2; ++axis) {
        const double lo = std::min(a[axis], b[axis]) / s, hi = std::max(a[axis], b[axis]) / s;
        for (long line = long(std::ceil(lo)); double(line) <= hi; ++line) {
          const double d = b[axis] - a[axis];
          if (std::abs(d) > 1e-15) cuts.push_back((double(line) * s - a[axis]) / d);
        }
      }
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        const double t0 = std::clamp(cuts[c], 0.0, 1.0), t1 = std::clamp(cuts[c + 1], 0.0, 1.0);
        if (t1 - t0 < 1e-12) continue;
        const Vec2 p0 = a + t0 * (b - a), p1 = a + t1 * (b - a);
        const Vec2 mid = 0.5 * (p0 + p1);
        const long di = long(std::floor(mid.x() / s)), dj = long(std::floor(mid.y() / s));
        const Vec2 origin(double(di) * s, double(dj) * s);
        pieces.push_back({(p0 - origin) / s, (p1 - origin) / s, di, dj});
        reach = std::max({reach, std::abs(di) + 1, std::abs(dj) + 1});
      }
    }
    std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& p, const Piece& q) {
      return std::pair(p.dj, p.di) < std::pair(q.dj, q.di);
    });
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (cells.empty() || cells.back().di != pieces[k].di || cells.back().dj != pieces[k].dj) {
        cells.push_back({pieces[k].di, pieces[k].dj, k, 0});
      }
      ++cells.back().count;
    }
    const auto span = static_cast<long>(std::floor(poly.circumradius_m / s));
    for (long dj = -span; dj <= span; ++dj)
      for (long di = -span; di <= span; ++di)
        if (poly.contains(Vec2(double(di), double(dj)) * s)) inside.emplace_back(di, dj);
    reach = std::max(reach, span);
  }
};

/// The grid's nodes as the bilinear surface sees them: a node outside the grid takes the
/// value of the nearest node inside (HeightGrid::bilinear clamps the same way), so a
/// stencil that reaches past the border needs no special case.
struct ClampedNodes {
  const HeightGrid& f;
  long last_i, last_j;
  explicit ClampedNodes(const HeightGrid& grid)
      : f(grid), last_i(long(grid.columns()) - 1), last_j(long(grid.rows()) - 1) {}
  double operator()(long i, long j) const noexcept {
    return f.at(std::size_t(std::clamp(i, 0L, last_i)), std::size_t(std::clamp(j, 0L, last_j)));
  }
};

/// The grid's nodes where the whole stencil is known to be inside.
struct InteriorNodes {
  const HeightGrid& f;
  double operator()(long i, long j) const noexcept { return f.at(std::size_t(i), std::size_t(j)); }
};

/// Largest value of the bilinear patch with corners h00..h11 along a straight piece
/// (cell coordinates), exactly.
double patch_max(double h00, double h10, double h01, double h11, const Vec2& a_cell, const Vec2& b_cell) {
  const double B = h10 - h00, C = h01 - h00, D = h11 - h10 - h01 + h00;
  const double a0 = a_cell.x(), a1 = b_cell.x() - a_cell.x();
  const double b0 = a_cell.y(), b1 = b_cell.y() - a_cell.y();
  const double g0 = h00 + B * a0 + C * b0 + D * a0 * b0;
  const double g1 = B * a1 + C * b1 + D * (a0 * b1 + a1 * b0);
  const double g2 = D * a1 * b1;
  double best = std::max(g0, g0 + g1 + g2);
  if (g2 < 0.0) {
    const double t = -g1 / (2.0 * g2);
    if (t > 0.0 && t < 1.0) best = std::max(best, g0 + t * (g1 + t * g2));
  }
  // NaN heights stay NaN: never a clear floor.
  return std::isnan(g0 + g1 + g2) ? std::numeric_limits<double>::quiet_NaN() : best;
}

template <class Nodes>
double stencil_dilation(const Nodes& node, const DilationStencil& st, long i, long j) {
  double top = node(i, j);
  for (const auto& [di, dj] : st.inside) {
    const double v = node(i + di, j + dj);
    if (std::isnan(v)) return v;
    top = std::max(top, v);
  }
  for (const auto& cell : st.cells) {
    const long ci = i + cell.di, cj = j + cell.dj;
    // A bilinear patch never exceeds its highest corner: most cells cannot raise the top.
    const double h00 = node(ci, cj), h10 = node(ci + 1, cj), h01 = node(ci, cj + 1), h11 = node(ci + 1, cj + 1);
    if (std::isnan(h00 + h10 + h01 + h11)) return std::numeric_limits<double>::quiet_NaN();
    if (std::max({h00, h10, h01, h11}) <= top) continue;
    for (std::size_t k = cell.first; k < cell.first + cell.count; ++k) {
      const auto& e = st.pieces[k];
      const double v = patch_max(h00, h10, h01, h11, e.a, e.b);
      if (std::isnan(v)) return v;
      top = std::max(top, v);
    }
  }
  return top;
}

}  // namespace

HeightGrid dilate_height_grid(const HeightGrid& field, double radius_m) {
  HeightGrid out = field;
  if (!(radius_m > 0.0)) return out;
  dilate_height_grid_region(field, radius_m, field.bounds(), out);
  return out;
}

void dilate_height_grid_region(const HeightGrid& field, double radius_m, const MapBounds& box,
                               HeightGrid& dilated) {
  if (!(radius_m > 0.0)) {
    std::size_t i0, i1, j0, j1;
    field.node_range(box, i0, i1, j0, j1);
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i) dilated.at(i, j) = field.at(i, j);
    return;
  }
  const DilationPolygon poly(radius_m);
  const DilationStencil stencil(poly, field.spacing_m());
  const double grow = poly.circumradius_m;
  const MapBounds reach{box.x_min_m - grow, box.x_max_m + grow, box.y_min_m - grow, box.y_max_m + grow};
  std::size_t i0, i1, j0, j1;
  field.node_range(reach, i0, i1, j0, j1);
  // Nodes whose stencil reaches past the border read clamped nodes, the surface
  // bilinear interpolation gives there; the others skip the clamping.
  const long r = stencil.reach;
  const InteriorNodes interior_nodes{field};
  const ClampedNodes clamped_nodes(field);
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const long li = long(i), lj = long(j);
      const bool interior = li >= r && lj >= r && li + r < long(field.columns()) && lj + r < long(field.rows());
      dilated.at(i, j) = interior ? stencil_dilation(interior_nodes, stencil, li, lj)
                                  : stencil_dilation(clamped_nodes, stencil, li, lj);
    }
  }
}

}  // namespace uavplan
