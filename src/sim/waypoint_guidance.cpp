#include "uavplan/sim/waypoint_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace uavplan {

namespace {

bool passed_bisector(const Vec3& position, const Vec3& prev, const Vec3& here, const Vec3& next) {
  Vec2 in = horizontal(here) - horizontal(prev);
  Vec2 out = horizontal(next) - horizontal(here);
  if (in.norm() < 1e-9 && out.norm() < 1e-9) return true;
  if (in.norm() > 1e-9) in.normalize();
  if (out.norm() > 1e-9) out.normalize();
  Vec2 normal = in + out;
  // A reversal has no bisector; fall back to the incoming direction.
  if (normal.norm() < 1e-6) normal = in.norm() > 0.0 ? in : out;
  return normal.dot(horizontal(position) - horizontal(here)) > 0.0;
}

}  // namespace

std::vector<double> cumulative_length_m(std::span<const Vec3> plan) {
  std::vector<double> s(plan.size(), 0.0);
  for (std::size_t i = 1; i < plan.size(); ++i) s[i] = s[i - 1] + (plan[i] - plan[i - 1]).norm();
  return s;
}

std::size_t WaypointGuidance::advance_target(const Vec3& position, std::span<const Vec3> plan,
                                             std::size_t target) const noexcept {
  if (plan.size() < 2) return plan.empty() ? 0 : plan.size() - 1;
  target = std::clamp<std::size_t>(target, 1, plan.size() - 1);
  while (target + 1 < plan.size()) {
    const Vec3& here = plan[target];
    const bool reached = (position - here).norm() <= options_.acceptance_radius_m;
    if (!reached && !passed_bisector(position, plan[target - 1], here, plan[target + 1])) break;
    ++target;
  }
  return target;
}

PlanPosition WaypointGuidance::locate(const Vec3& position, std::span<const Vec3> plan,
                                      std::size_t target) const noexcept {
  PlanPosition where;
  if (plan.size() < 2) {
    where.target = 0;
    where.point = plan.empty() ? position : plan.front();
    return where;
  }
  where.target = std::clamp<std::size_t>(target, 1, plan.size() - 1);
  const Vec3& a = plan[where.target - 1];
  const Vec3& b = plan[where.target];
  const Vec2 ab = horizontal(b) - horizontal(a);
  const double len2 = ab.squaredNorm();
  where.t = len2 > 1e-12 ? std::clamp(ab.dot(horizontal(position) - horizontal(a)) / len2, 0.0, 1.0)
                         : 1.0;
  where.point = a + where.t * (b - a);
  double s = 0.0;
  for (std::size_t i = 1; i < where.target; ++i) s += (plan[i] - plan[i - 1]).norm();
  where.s_m = s + where.t * (b - a).norm();
  return where;
}

Vec3 point_along_plan(std::span<const Vec3> plan, const PlanPosition& from, double distance_m) noexcept {
  if (plan.size() < 2) return from.point;
  std::size_t seg = std::max<std::size_t>(from.target, 1);
  Vec3 p = from.point;
  double left = distance_m;
  while (seg < plan.size()) {
    const double to_end = (plan[seg] - p).norm();
    if (left <= to_end) return to_end > 1e-12 ? Vec3(p + (left / to_end) * (plan[seg] - p)) : p;
    left -= to_end;
    p = plan[seg];
    ++seg;
  }
  return plan.back();
}

RateCommand WaypointGuidance::command(const VehicleState& state, std::span<const Vec3> plan,
                                      std::size_t target) const noexcept {
  RateCommand cmd;
  if (plan.size() < 2) return cmd;
  const PlanPosition where = locate(state.position, plan, target);
  const double look = options_.lookahead_m;
  const Vec3 carrot = point_along_plan(plan, where, look);
  const Vec2 to_carrot = horizontal(carrot) - horizontal(state.position);
  if (to_carrot.norm() > 1e-6) {
    const double wanted_yaw = std::atan2(to_carrot.y(), to_carrot.x());
    cmd.yaw_rate_radps = options_.yaw_gain_per_s * wrap_angle_rad(wanted_yaw - state.yaw_rad);
  }

  const std::size_t n = std::max<std::size_t>(options_.vertical_samples, 1);
  const double min_horizontal = look / double(n);
  double wanted_pitch = -std::numbers::pi / 2.0;
  for (std::size_t i = 1; i <= n; ++i) {
    const Vec3 q = point_along_plan(plan, where, look * double(i) / double(n));
    const double h = std::max((horizontal(q) - horizontal(state.position)).norm(), min_horizontal);
    wanted_pitch = std::max(wanted_pitch, std::atan2(q.z() - state.position.z(), h));
  }
  cmd.pitch_rate_radps = options_.pitch_gain_per_s * (wanted_pitch - state.pitch_rad);
  return cmd;
}

}  // namespace uavplan
