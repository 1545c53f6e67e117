#include "uavplan/vehicle/flown_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uavplan {

namespace {

double wrap(double a) {
  while (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

/// Consecutive samples breaking one kind: reported once, at the worst.
class Run {
 public:
  explicit Run(ViolationKind kind) : kind_(kind) {}
  void observe(bool broken, double amount, std::size_t at, const Vec3& where, std::vector<Violation>& out) {
    if (!broken) {
      flush(out);
      return;
    }
    if (!active_ || amount > worst_.amount) worst_ = {kind_, at, where, amount};
    active_ = true;
  }
  void flush(std::vector<Violation>& out) {
    if (active_) out.push_back(worst_);
    active_ = false;
  }

 private:
  ViolationKind kind_;
  bool active_ = false;
  Violation worst_{};
};

}  // namespace

std::vector<Violation> check_flown_dynamics(std::span<const Vec3> p, std::span<const double> t, const VehicleLimits& v,
                                            const FlownDynamicsTolerance& tol) {
  std::vector<Violation> out;
  const std::size_t n = std::min(p.size(), t.size());
  Run order(ViolationKind::TimeOrder), speed(ViolationKind::Speed), yaw(ViolationKind::TurnRate),
      pitch(ViolationKind::PitchRate);
  const double low = v.speed_mps * (1.0 - tol.speed_fraction), high = v.speed_mps * (1.0 + tol.speed_fraction);
  const double yaw_max = v.max_yaw_rate_radps * (1.0 + tol.rate_fraction) + tol.rate_floor_radps;
  const double pitch_max = v.max_pitch_rate_radps * (1.0 + tol.rate_fraction) + tol.rate_floor_radps;
  for (std::size_t i = 1; i < n; ++i) {
    const double dt = t[i] - t[i - 1];
    order.observe(!(dt > 0.0), t[i - 1] - t[i], i, p[i], out);
    if (!(dt > 0.0)) continue;  // no speed or rate without time
    const double s = (p[i] - p[i - 1]).norm() / dt;
    speed.observe(s < low || s > high, s < low ? low - s : s - high, i, p[i], out);
    if (i + 1 >= n || !(t[i + 1] > t[i])) continue;
    // The rates between the chords before and after sample i.
    const Vec3 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    const double ha = std::hypot(a.x(), a.y()), hb = std::hypot(b.x(), b.y());
    const double mid_dt = 0.5 * (t[i + 1] - t[i - 1]);
    if (ha > 1e-9 && hb > 1e-9) {
      const double dpsi = std::abs(wrap(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
      // The radius that passes within corner_m of the corner, and the rate it takes.
      const double cut = 1.0 / std::cos(0.5 * dpsi) - 1.0;
      const double corner_m = tol.corner_m > 0.0 ? tol.corner_m : v.tracking_tolerance_m;
      const double radius = cut > 0.0 ? corner_m / cut : std::numeric_limits<double>::infinity();
      const double turn = std::max(dpsi / mid_dt, v.speed_mps / radius);
      yaw.observe(turn > yaw_max, turn - v.max_yaw_rate_radps, i, p[i], out);
    }
    const double ga = std::atan2(a.z(), ha), gb = std::atan2(b.z(), hb);
    const double bend = std::abs(gb - ga) / mid_dt;
    pitch.observe(bend > pitch_max, bend - v.max_pitch_rate_radps, i, p[i], out);
  }
  order.flush(out);
  speed.flush(out);
  yaw.flush(out);
  pitch.flush(out);
  return out;
}

std::vector<Violation> check_tracking(std::span<const Vec3> points, const FlyablePath& certified,
                                      const VehicleLimits& v) {
  std::vector<Violation> out;
  if (certified.pieces.empty()) return out;
  const std::vector<Vec3> path = certified.densify(0.5);
  Run far(ViolationKind::Tracking);
  std::size_t hint = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = hint;
    for (std::size_t k = hint; k < path.size() && k < hint + 4000; ++k) {
      const double h = (horizontal(path[k]) - horizontal(points[i])).norm();
      if (h < best) best = h, best_k = k;
    }
    hint = best_k;
    // The densification's half step is the nearest point's error: it counts for the track.
    const double off = std::max(0.0, best - 0.25);
    far.observe(off > v.tracking_tolerance_m, off - v.tracking_tolerance_m, i, points[i], out);
  }
  far.flush(out);
  return out;
}

}  // namespace uavplan
