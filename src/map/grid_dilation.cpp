#include "uavplan/map/grid_dilation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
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
  const double grow = poly.circumradius_m;
  const MapBounds reach{box.x_min_m - grow, box.x_max_m + grow, box.y_min_m - grow, box.y_max_m + grow};
  std::size_t i0, i1, j0, j1;
  field.node_range(reach, i0, i1, j0, j1);
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) dilated.at(i, j) = node_dilation(field, poly, i, j);
  }
}

}  // namespace uavplan
