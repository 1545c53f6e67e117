#include "uavplan/map/no_fly_zone.hpp"

#include "uavplan/map/polygon.hpp"

namespace uavplan {

bool NoFlyZone::contains_horizontal(const Vec2& p) const noexcept {
  if (shape == Shape::Circle) return (p - centre).squaredNorm() <= radius_m * radius_m;
  return point_in_polygon(p, polygon);
}

MapBounds NoFlyZone::footprint_bounds() const noexcept {
  if (shape == Shape::Circle) {
    return {centre.x() - radius_m, centre.x() + radius_m, centre.y() - radius_m, centre.y() + radius_m};
  }
  return polygon_bounds(polygon);
}

}  // namespace uavplan
