#include "uavplan/scenario/pop_up_event.hpp"

#include <algorithm>

#include "uavplan/map/shape_intervals.hpp"

namespace uavplan {

double PopUpEvent::reach_distance_m(const Vec2& p, const ThreatReach& reach, double unit_m) const {
  if (threat) {
    const Vec2 by_probability = threat->influence_half_axes_m(reach.probability, unit_m);
    const Vec2 by_height = threat->support_half_extent_m(std::max(reach.height_m, 1e-9), unit_m);
    // Two ellipses of the same shape and centre: the larger holds the other.
    const Vec2 half = by_height.x() > by_probability.x() ? by_height : by_probability;
    return distance_to_ellipse(p, {threat->x_m, threat->y_m}, half);
  }
  if (no_fly_zone->shape == NoFlyZone::Shape::Circle) {
    return std::max(0.0, (p - no_fly_zone->centre).norm() - no_fly_zone->radius_m);
  }
  return distance_to_polygon(p, no_fly_zone->polygon);
}

}  // namespace uavplan
