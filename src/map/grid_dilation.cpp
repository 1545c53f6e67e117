#include "uavplan/map/grid_dilation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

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

/// The polygon's edges split where they cross the two grid lines through the node, each
/// piece tagged with the quadrant (cell) it lies in: when the polygon is smaller than a
/// cell, every piece is inside one of the node's four cells, whose bilinear patch along it
/// is a quadratic.
struct QuadrantEdges {
  struct Piece {
    Vec2 a, b;    ///< offsets from the node, metres
    int di, dj;   ///< the cell is (i + di, j + dj): di, dj in {-1, 0}
  };
  std::array<Piece, dilation_polygon_sides + 4> pieces{};
  std::size_t count = 0;

  explicit QuadrantEdges(const DilationPolygon& poly) {
    for (int k = 0; k < dilation_polygon_sides; ++k) {
      const Vec2 a = poly.vertex[k];
      const Vec2 b = poly.vertex[(k + 1) % dilation_polygon_sides];
      // The vertices are never on an axis (they sit half a step off the tangent points,
      // which include the axes): an edge crosses at most one axis.
      double t = -1.0;
      if ((a.x() > 0) != (b.x() > 0)) t = a.x() / (a.x() - b.x());
      if ((a.y() > 0) != (b.y() > 0)) t = a.y() / (a.y() - b.y());
      if (t > 0.0 && t < 1.0) {
        const Vec2 m = a + t * (b - a);
        add(a, m);
        add(m, b);
      } else {
        add(a, b);
      }
    }
  }
  void add(const Vec2& a, const Vec2& b) {
    const Vec2 mid = 0.5 * (a + b);
    pieces[count++] = {a, b, mid.x() > 0 ? 0 : -1, mid.y() > 0 ? 0 : -1};
  }
};

/// Largest value of the bilinear patch of cell (ci, cj) along a straight piece, exactly.
double patch_max(const HeightGrid& f, std::size_t ci, std::size_t cj, const Vec2& a_cell, const Vec2& b_cell) {
  const double h00 = f.at(ci, cj), h10 = f.at(ci + 1, cj), h01 = f.at(ci, cj + 1), h11 = f.at(ci + 1, cj + 1);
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

double interior_node_dilation(const HeightGrid& f, const QuadrantEdges& edges, std::size_t i, std::size_t j) {
  double top = f.at(i, j);
  const double s = f.spacing_m();
  for (std::size_t k = 0; k < edges.count; ++k) {
    const auto& e = edges.pieces[k];
    const std::size_t ci = std::size_t(long(i) + e.di), cj = std::size_t(long(j) + e.dj);
    // Cell-local coordinates: the node is at (-di, -dj) in its cell.
    const Vec2 origin(double(-e.di), double(-e.dj));
    const double v = patch_max(f, ci, cj, origin + e.a / s, origin + e.b / s);
    if (std::isnan(v)) return v;
    top = std::max(top, v);
  }
  return top;
}

double node_dilation(const HeightGrid& f, const DilationPolygon& poly, std::size_t i, std::size_t j) {
  const Vec2 centre(f.node_x_m(i), f.node_y_m(j));
  double top = f.at(i, j);
  // Nodes inside the polygon.
  const double reach = poly.circumradius_m / f.spacing_m();
  const auto span = static_cast<long>(std::floor(reach));
  for (long dj = -span; dj <= span; ++dj) {
    for (long di = -span; di <= span; ++di) {
      const long ii = long(i) + di;
      const long jj = long(j) + dj;
      if (ii < 0 || jj < 0 || ii >= long(f.columns()) || jj >= long(f.rows())) continue;
      if (!poly.contains(Vec2(double(di), double(dj)) * f.spacing_m())) continue;
      top = std::max(top, f.at(std::size_t(ii), std::size_t(jj)));
    }
  }
  // Its edges, exactly.
  PieceQuery precise;
  precise.precise = true;
  for (int k = 0; k < dilation_polygon_sides; ++k) {
    const Vec2 a = centre + poly.vertex[k];
    const Vec2 b = centre + poly.vertex[(k + 1) % dilation_polygon_sides];
    const PathPiece edge = PathPiece::line(Vec3(a.x(), a.y(), 0.0), Vec3(b.x(), b.y(), 0.0), 0);
    top = std::max(top, f.max_on_piece(edge, 1.0, 0.0, precise).value);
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
  const QuadrantEdges edges(poly);
  const double grow = poly.circumradius_m;
  const MapBounds reach{box.x_min_m - grow, box.x_max_m + grow, box.y_min_m - grow, box.y_max_m + grow};
  std::size_t i0, i1, j0, j1;
  field.node_range(reach, i0, i1, j0, j1);
  // A polygon inside the node's four cells (the usual case: a margin of tens of metres on
  // a grid of tens to hundreds) takes the fast path; border nodes and wide margins walk.
  const bool small = poly.circumradius_m < field.spacing_m();
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const bool interior = i >= 1 && j >= 1 && i + 1 < field.columns() && j + 1 < field.rows();
      dilated.at(i, j) = small && interior ? interior_node_dilation(field, edges, i, j)
                                           : node_dilation(field, poly, i, j);
    }
  }
}

}  // namespace uavplan
