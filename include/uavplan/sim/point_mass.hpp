#pragma once
#include "uavplan/core/vec.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"

namespace uavplan {

/// State of the point-mass vehicle of eq. 2: position, yaw theta (from +x towards +y,
/// radians) and pitch phi (flight-path angle, positive up, radians). Speed is constant.
struct VehicleState {
  Vec3 position = Vec3::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;
  double time_s = 0.0;
};

/// Rates the guidance asks for; the kinematics clamp them to the vehicle's limits.
struct RateCommand {
  double yaw_rate_radps = 0.0;    ///< eta
  double pitch_rate_radps = 0.0;  ///< mu
};

/// The rates actually applied in one step (after clamping), for the flown-state record.
struct AppliedRates {
  double yaw_rate_radps = 0.0;
  double pitch_rate_radps = 0.0;
};

/// Eq. 2: x' = V cos(theta) cos(phi), y' = V sin(theta) cos(phi), z' = V sin(phi),
/// theta' = eta, phi' = mu, with |eta| <= max_yaw_rate, |mu| <= max_pitch_rate and
/// |phi| <= max_climb (eq. 7 holds for the flown path too). The rates are held over the
/// step and the position is integrated with the mean of the old and new angles, which is
/// exact to second order in dt.
class PointMassKinematics {
 public:
  explicit PointMassKinematics(const VehicleLimits& limits) noexcept : limits_(limits) {}

  AppliedRates step(VehicleState& state, const RateCommand& command, double dt_s) const noexcept;

  /// Smallest horizontal turn radius at full yaw rate, metres (V / eta).
  double turn_radius_m() const noexcept;
  const VehicleLimits& limits() const noexcept { return limits_; }

 private:
  VehicleLimits limits_;
};

/// Wraps an angle to (-pi, pi].
double wrap_angle_rad(double angle) noexcept;

}  // namespace uavplan
