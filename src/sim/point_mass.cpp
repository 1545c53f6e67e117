#include "uavplan/sim/point_mass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uavplan {

double wrap_angle_rad(double angle) noexcept {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - std::numbers::pi;
}

double PointMassKinematics::turn_radius_m() const noexcept {
  return limits_.max_yaw_rate_radps > 0.0 ? limits_.speed_mps / limits_.max_yaw_rate_radps
                                          : std::numeric_limits<double>::infinity();
}

AppliedRates PointMassKinematics::step(VehicleState& state, const RateCommand& command, double dt_s) const noexcept {
  const double eta_max = limits_.max_yaw_rate_radps;
  const double mu_max = limits_.max_pitch_rate_radps;
  const double eta = std::clamp(command.yaw_rate_radps, -eta_max, eta_max);
  double mu = std::clamp(command.pitch_rate_radps, -mu_max, mu_max);
  // The pitch itself is bounded by the climb limit: shorten the pitch rate instead of
  // clipping the angle afterwards, so that the recorded rate is the one applied.
  const double phi_max = limits_.max_climb_rad;
  const double phi_wanted = state.pitch_rad + mu * dt_s;
  if (phi_wanted > phi_max) mu = (phi_max - state.pitch_rad) / dt_s;
  if (phi_wanted < -phi_max) mu = (-phi_max - state.pitch_rad) / dt_s;

  const double yaw0 = state.yaw_rad;
  const double pitch0 = state.pitch_rad;
  const double yaw1 = yaw0 + eta * dt_s;
  const double pitch1 = std::clamp(pitch0 + mu * dt_s, -phi_max, phi_max);
  const double yaw_mid = 0.5 * (yaw0 + yaw1);
  const double pitch_mid = 0.5 * (pitch0 + pitch1);
  const double v = limits_.speed_mps;
  state.position +=
      dt_s * v *
      Vec3(std::cos(yaw_mid) * std::cos(pitch_mid), std::sin(yaw_mid) * std::cos(pitch_mid), std::sin(pitch_mid));
  state.yaw_rad = wrap_angle_rad(yaw1);
  state.pitch_rad = pitch1;
  state.time_s += dt_s;
  return {eta, mu};
}

}  // namespace uavplan
