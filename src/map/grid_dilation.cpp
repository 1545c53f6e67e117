#include "uavplan/map/grid_dilation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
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
  /// A piece from (a0, b0) to (a0 + a1, b0 + b1) in cell coordinates, with the product
  /// patch_max needs for every node kept.
  struct Piece {
    double a0, a1, b0, b1, cross;  ///< cross = a0 b1 + a1 b0
    long di, dj;                   ///< the cell is (i + di, j + dj)
  };
  std::vector<Piece> pieces;  ///< grouped by cell
  /// Pieces [first, first + count) lie in cell (i + di, j + dj), within the box
  /// [x_lo, x_hi] x [y_lo, y_hi] of the cell's coordinates.
  struct Cell {
    long di, dj;
    std::size_t first, count;
    double x_lo = 1.0, x_hi = 0.0, y_lo = 1.0, y_hi = 0.0;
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
        const Vec2 from = (p0 - origin) / s, to = (p1 - origin) / s;
        const double a0 = from.x(), a1 = to.x() - from.x(), b0 = from.y(), b1 = to.y() - from.y();
        pieces.push_back({a0, a1, b0, b1, a0 * b1 + a1 * b0, di, dj});
        reach = std::max({reach, std::abs(di) + 1, std::abs(dj) + 1});
      }
    }
    std::stable_sort(pieces.begin(), pieces.end(),
                     [](const Piece& p, const Piece& q) { return std::pair(p.dj, p.di) < std::pair(q.dj, q.di); });
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (cells.empty() || cells.back().di != pieces[k].di || cells.back().dj != pieces[k].dj) {
        cells.push_back({pieces[k].di, pieces[k].dj, k, 0});
      }
      Cell& cell = cells.back();
      ++cell.count;
      const Piece& p = pieces[k];
      cell.x_lo = std::min({cell.x_lo, p.a0, p.a0 + p.a1}), cell.x_hi = std::max({cell.x_hi, p.a0, p.a0 + p.a1});
      cell.y_lo = std::min({cell.y_lo, p.b0, p.b0 + p.b1}), cell.y_hi = std::max({cell.y_hi, p.b0, p.b0 + p.b1});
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

/// The bilinear patch h00 + B x + C y + D x y of one cell.
struct Patch {
  double h00, B, C, D;
  Patch() = default;  ///< uninitialised: a scratch slot
  Patch(double h00_, double h10, double h01, double h11)
      : h00(h00_), B(h10 - h00_), C(h01 - h00_), D(h11 - h10 - h01 + h00_) {}
};

/// Largest value of the patch along a straight piece, exactly: along it the patch is the
/// quadratic g0 + g1 t + g2 t^2, t in [0, 1].
inline double patch_max(const Patch& p, const DilationStencil::Piece& e) {
  const double g0 = p.h00 + p.B * e.a0 + p.C * e.b0 + p.D * e.a0 * e.b0;
  const double g1 = p.B * e.a1 + p.C * e.b1 + p.D * e.cross;
  const double g2 = p.D * e.a1 * e.b1;
  const double end = g0 + g1 + g2;
  double best = std::max(g0, end);
  if (g2 < 0.0) {
    const double t = -g1 / (2.0 * g2);
    if (t > 0.0 && t < 1.0) best = std::max(best, g0 + t * (g1 + t * g2));
  }
  // NaN heights stay NaN: never a clear floor.
  return std::isnan(end) ? std::numeric_limits<double>::quiet_NaN() : best;
}

/// An upper bound of the patch over the cell's pieces: the largest of its values at the
/// corners of their box (a bilinear patch is linear along each axis, so over a rectangle
/// it peaks at a corner). Most margins are a fraction of a cell, so the box is a small
/// corner of the cell, and this bound is far tighter than the cell's highest node.
inline double box_bound(const Patch& p, const DilationStencil::Cell& cell) {
  auto at_column = [&](double x) {
    const double base = p.h00 + p.B * x, slope = p.C + p.D * x;
    return base + std::max(slope * cell.y_lo, slope * cell.y_hi);
  };
  return std::max(at_column(cell.x_lo), at_column(cell.x_hi));
}

/// Largest value of the patch along the cell's pieces, or NaN if any is.
double cell_max(const Patch& patch, const DilationStencil& st, const DilationStencil::Cell& cell, double top) {
  for (std::size_t k = cell.first; k < cell.first + cell.count; ++k) {
    const double v = patch_max(patch, st.pieces[k]);
    if (std::isnan(v)) return v;
    top = std::max(top, v);
  }
  return top;
}

/// What one stencil cell can still add: nothing (a bound no higher than the top so far:
/// its highest node, or the bound over its pieces), or its patch to walk. The slack
/// covers the rounding of both the bound and patch_max (a few ulps of the heights), so a
/// skipped cell could not have raised the top by even a rounding: the result is the same
/// to the bit. A NaN corner makes the node NaN, as before.
struct CellBound {
  double bound;
  Patch patch;
};

template <class Nodes>
inline __attribute__((always_inline)) void bound_cell(const Nodes& node, const DilationStencil::Cell& cell, long i,
                                                      long j, double top, CellBound& out) {
  const long ci = i + cell.di, cj = j + cell.dj;
  const double h00 = node(ci, cj), h10 = node(ci + 1, cj), h01 = node(ci, cj + 1), h11 = node(ci + 1, cj + 1);
  if (std::isnan(h00 + h10 + h01 + h11)) {
    out.bound = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  // A bilinear patch never exceeds its highest corner (most cells cannot raise the top),
  // nor the bound over its pieces' box.
  const double highest = std::max({h00, h10, h01, h11});
  if (highest <= top) {
    out.bound = top;
    return;
  }
  out.patch = Patch(h00, h10, h01, h11);
  const double slack = 1e-10 * (1.0 + std::max(std::abs(highest), std::abs(std::min({h00, h10, h01, h11}))));
  out.bound = std::min(highest, box_bound(out.patch, cell) + slack);
}

/// Stencils of at most this many cells are walked highest bound first.
constexpr std::size_t ordered_cells = 16;

template <class Nodes>
double stencil_dilation(const Nodes& node, const DilationStencil& st, long i, long j) {
  double top = node(i, j);
  for (const auto& [di, dj] : st.inside) {
    const double v = node(i + di, j + dj);
    if (std::isnan(v)) return v;
    top = std::max(top, v);
  }
  const std::size_t n = st.cells.size();
  if (n > ordered_cells) {
    CellBound b;
    for (const auto& cell : st.cells) {
      bound_cell(node, cell, i, j, top, b);
      if (std::isnan(b.bound)) return b.bound;
      if (b.bound <= top) continue;
      top = cell_max(b.patch, st, cell, top);
      if (std::isnan(top)) return top;
    }
    return top;
  }
  // The cell with the highest bound first: on a slope it holds the maximum, and the
  // others' bounds are then mostly below it (callgrind of the paper mountain's plan: the
  // walks' instructions 66 M with the box bound alone, 37 M in this order). The maximum
  // does not depend on the order.
  std::array<CellBound, ordered_cells> bounds;
  std::size_t first = 0;
  for (std::size_t k = 0; k < n; ++k) {
    bound_cell(node, st.cells[k], i, j, top, bounds[k]);
    if (std::isnan(bounds[k].bound)) return bounds[k].bound;
    if (bounds[k].bound > bounds[first].bound) first = k;
  }
  for (std::size_t step = 0; step < n; ++step) {
    const std::size_t k = step == 0 ? first : (step <= first ? step - 1 : step);
    if (bounds[k].bound <= top) continue;
    top = cell_max(bounds[k].patch, st, st.cells[k], top);
    if (std::isnan(top)) return top;
  }
  return top;
}

/// Larger of two heights, NaN if either is.
double max_or_nan(double a, double b) noexcept { return std::isnan(a) || a > b ? a : b; }

/// The largest node within `reach` nodes along each axis of every node of a region, NaN
/// where one of them is: every node a stencil reads lies in that square. Built with a
/// row pass and a column pass, so each node costs about 4 reach + 2 reads, not a stencil.
class WindowMax {
 public:
  WindowMax() = default;  ///< empty: not to be read
  WindowMax(const HeightGrid& f, long reach, std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1)
      : reach_(reach),
        i0_(long(i0)),
        columns_(long(i1 - i0 + 1)),
        r0_(std::max(0L, long(j0) - reach)),
        r1_(std::min(long(f.rows()) - 1, long(j1) + reach)) {
    const long last_i = long(f.columns()) - 1;
    rows_.resize(std::size_t((r1_ - r0_ + 1) * columns_));
    for (long r = r0_; r <= r1_; ++r) {
      double* out = &rows_[std::size_t((r - r0_) * columns_)];
      for (long c = 0; c < columns_; ++c) {
        const long i = i0_ + c;
        double top = f.at(std::size_t(std::max(0L, i - reach)), std::size_t(r));
        for (long k = std::max(0L, i - reach) + 1; k <= std::min(last_i, i + reach); ++k)
          top = max_or_nan(top, f.at(std::size_t(k), std::size_t(r)));
        out[c] = top;
      }
    }
  }
  double at(std::size_t i, std::size_t j) const noexcept {
    const long c = long(i) - i0_, lj = long(j);
    const long first = std::max(r0_, lj - reach_), last = std::min(r1_, lj + reach_);
    double top = rows_[std::size_t((first - r0_) * columns_ + c)];
    for (long r = first + 1; r <= last; ++r) top = max_or_nan(top, rows_[std::size_t((r - r0_) * columns_ + c)]);
    return top;
  }

 private:
  long reach_ = 0, i0_ = 0, columns_ = 0, r0_ = 0, r1_ = 0;
  std::vector<double> rows_;
};

}  // namespace

/// What a dilator keeps between calls: the stencil, built once for a radius and spacing.
struct GridDilator::Stencil {
  DilationPolygon polygon;
  DilationStencil stencil;
  /// Where a node is the highest of its window, no piece can rise above it: the node is
  /// its own dilation (flat ground, ridge tops), and the stencil is not walked. The window
  /// costs about 4 r + 2 reads a node, so it is built only for stencils that read many
  /// more (a margin of several cells; one of under a cell reads 17 nodes, and the window
  /// would cost more than it saves on a mountain's slopes).
  bool use_window;
  Stencil(double radius_m, double spacing_m)
      : polygon(radius_m),
        stencil(polygon, spacing_m),
        use_window(stencil.inside.size() + 4 * stencil.cells.size() > std::size_t(8 * (2 * stencil.reach + 1))) {}
};

GridDilator::GridDilator(double radius_m, double spacing_m) {
  if (radius_m > 0.0) stencil_ = std::make_shared<const Stencil>(radius_m, spacing_m);
}

MapBounds GridDilator::reach(const MapBounds& box) const {
  return stencil_ ? box.grown(stencil_->polygon.circumradius_m) : box;
}

void GridDilator::dilate(const HeightGrid& field, std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1,
                         HeightGrid& out) const {
  if (!stencil_) {
    for (std::size_t j = j0; j <= j1; ++j)
      for (std::size_t i = i0; i <= i1; ++i) out.set_keeping_summary(i, j, field.at(i, j));
    return;
  }
  const DilationStencil& stencil = stencil_->stencil;
  // Nodes whose stencil reaches past the border read clamped nodes, the surface
  // bilinear interpolation gives there; the others skip the clamping.
  const long r = stencil.reach;
  const InteriorNodes interior_nodes{field};
  const ClampedNodes clamped_nodes(field);
  const bool use_window = stencil_->use_window;
  WindowMax window;
  if (use_window) window = WindowMax(field, r, i0, i1, j0, j1);
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double centre = field.at(i, j);
      if (use_window && window.at(i, j) <= centre) {
        out.set_keeping_summary(i, j, centre);
        continue;
      }
      const long li = long(i), lj = long(j);
      const bool interior = li >= r && lj >= r && li + r < long(field.columns()) && lj + r < long(field.rows());
      out.set_keeping_summary(i, j,
                              interior ? stencil_dilation(interior_nodes, stencil, li, lj)
                                       : stencil_dilation(clamped_nodes, stencil, li, lj));
    }
  }
}

HeightGrid dilate_height_grid(const HeightGrid& field, double radius_m) {
  HeightGrid out = field;
  if (!(radius_m > 0.0) || field.columns() == 0 || field.rows() == 0) return out;
  GridDilator(radius_m, field.spacing_m()).dilate(field, 0, field.columns() - 1, 0, field.rows() - 1, out);
  out.rebuild_summary();  // the copy carried the field's
  return out;
}

}  // namespace uavplan
