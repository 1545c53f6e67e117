#include "bare_limits.hpp"

#include <cmath>
#include <numbers>

#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/shape_intervals.hpp"

namespace uavplan::sim_detail {

bool breaks_bare_limits(const EquivalentDigitalMap& map, const VehicleLimits& v, const Vec3& p) {
  if (!map.bounds().contains(p.x(), p.y())) return false;
  if (p.z() - map.obstacle_height_m(p.x(), p.y()) < v.min_clearance_m) return true;
  const double r = v.min_lateral_clearance_m;
  if (r > 0.0 && map.obstacle_distance_m(p, p.z() - v.min_clearance_m, r) < r) return true;
  for (const NoFlyZone& z : map.no_fly_zones()) {
    if (p.z() < z.floor_m || p.z() > z.ceiling_m) continue;
    const double d = z.shape == NoFlyZone::Shape::Circle
                         ? (horizontal(p) - z.centre).norm() - z.radius_m
                         : distance_to_polygon(horizontal(p), z.polygon);
    if (d <= r) return true;
  }
  return false;
}

bool escape_exists(const EquivalentDigitalMap& map, const VehicleLimits& v, const VehicleState& state, double dt) {
  if (breaks_bare_limits(map, v, state.position)) return false;
  if (!(v.max_yaw_rate_radps > 0.0) || !(dt > 0.0)) return true;
  const PointMassKinematics kinematics(v);
  const double lap_s = 2.0 * std::numbers::pi / v.max_yaw_rate_radps;
  constexpr int straight_quarters = 8;
  for (int q = 0; q <= straight_quarters; ++q) {
    const double straight_s = q * lap_s / 4.0;
    for (const double rate : {v.max_yaw_rate_radps, -v.max_yaw_rate_radps}) {
      VehicleState s = state;
      bool clear = true;
      for (double t = 0.0; t < straight_s + lap_s && clear; t += dt) {
        kinematics.step(s, {t < straight_s ? 0.0 : rate, -s.pitch_rad / dt}, dt);
        clear = !breaks_bare_limits(map, v, s.position);
      }
      if (clear) return true;
    }
  }
  return false;
}

}  // namespace uavplan::sim_detail
