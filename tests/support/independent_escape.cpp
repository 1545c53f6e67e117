#include "independent_escape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace uavplan::test_support {

double worst_excess(const JudgeReport& r) {
  return std::max({r.below_clearance.amount_m, r.lateral.amount_m, r.zone_depth.amount_m, r.zone_margin.amount_m,
                   r.above_ceiling.amount_m, r.out_of_bounds.amount_m});
}

EscapeSearchResult search_escapes(const Scenario& s, const EscapeState& start, const JudgeOptions& options) {
  const VehicleLimits& v = s.vehicle;
  const double omega = v.max_yaw_rate_radps, mu = v.max_pitch_rate_radps, speed = v.speed_mps;
  const double lap_s = 2.0 * std::numbers::pi / omega;
  const double dt = 0.05;
  double top = start.position.z() + 200.0;
  if (v.ceiling.reference == Ceiling::Reference::AboveDatum) top = v.ceiling.value_m - 2.0;
  if (v.ceiling.reference == Ceiling::Reference::AboveGround) {
    top = analytic_ground_m(s, start.position.x(), start.position.y()) + v.ceiling.value_m - 2.0;
  }
  const double bottom = start.position.z() - 100.0;
  EscapeSearchResult best;
  best.least_worst_m = std::numeric_limits<double>::infinity();
  for (const double target : {start.position.z(), top, bottom}) {
    for (int eighths = 0; eighths <= 16; ++eighths) {
      for (const double turn : {omega, -omega}) {
        const double straight_s = eighths * lap_s / 8.0;
        std::vector<Vec3> track{start.position};
        std::vector<double> times{start.time_s};
        Vec3 p = start.position;
        double yaw = start.yaw_rad, pitch = start.pitch_rad;
        for (double t = 0.0; t < straight_s + 1.5 * lap_s; t += dt) {
          // The climb aims at the target altitude at the climb limit, levelling off near it.
          const double want = std::clamp((target - p.z()) / (speed * 2.0), -v.max_climb_rad, v.max_climb_rad);
          pitch += std::clamp(want - pitch, -mu * dt, mu * dt);
          const double yaw_rate = t < straight_s ? 0.0 : turn;
          const double mid_yaw = yaw + 0.5 * yaw_rate * dt;
          p += speed * dt *
               Vec3(std::cos(pitch) * std::cos(mid_yaw), std::cos(pitch) * std::sin(mid_yaw), std::sin(pitch));
          yaw += yaw_rate * dt;
          if (int(std::lround(t / dt)) % 10 == 9) {
            track.push_back(p);
            times.push_back(start.time_s + t + dt);
          }
        }
        const double worst = worst_excess(judge_independently(s, track, times, 0.0, options));
        // Its last lap: the circle it settles on.
        std::size_t settled = track.size();
        while (settled > 1 && times[settled - 1] > times.back() - lap_s) --settled;
        const std::span<const Vec3> tail(track.data() + settled - 1, track.size() - settled + 1);
        const std::span<const double> tail_t(times.data() + settled - 1, times.size() - settled + 1);
        if (worst_excess(judge_independently(s, tail, tail_t, 0.0, options)) <= options.tolerance_m) {
          best.least_worst_ending_clear_m = std::min(best.least_worst_ending_clear_m, worst);
        }
        if (worst < best.least_worst_m) {
          best.least_worst_m = worst;
          best.best = "straight " + std::to_string(straight_s) + " s, turn " + (turn > 0 ? "left" : "right") + " to " +
                      std::to_string(target) + " m";
        }
      }
    }
  }
  return best;
}

}  // namespace uavplan::test_support
