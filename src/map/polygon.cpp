#include "uavplan/map/polygon.hpp"

#include <algorithm>
#include <limits>

namespace uavplan {

bool point_in_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

MapBounds polygon_bounds(std::span<const Vec2> ring) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  MapBounds box{inf, -inf, inf, -inf};
  for (const Vec2& v : ring) {
    box.x_min_m = std::min(box.x_min_m, v.x());
    box.x_max_m = std::max(box.x_max_m, v.x());
    box.y_min_m = std::min(box.y_min_m, v.y());
    box.y_max_m = std::max(box.y_max_m, v.y());
  }
  return box;
}

}  // namespace uavplan
