#pragma once
#include <numbers>
#include <optional>

#include "uavplan/core/vec.hpp"

namespace uavplan {

/// Optional upper altitude limit: above the datum (AMSL) or above the ground below (AGL).
struct Ceiling {
  enum class Reference { None, AboveDatum, AboveGround };
  Reference reference = Reference::None;
  double value_m = 0.0;
};

/// Point-mass vehicle and its manoeuvre limits (SPEC §4, eqs. 2-7). Defaults are the
/// paper's where it gives them.
struct VehicleLimits {
  double speed_mps = 50.0;
  /// l_min (eq. 3): shortest segment except the last; also the sparse A* step.
  double min_leg_length_m = 1000.0;
  /// l_max (eq. 4) as an absolute length; when absent, max_range_factor x |start-goal|.
  std::optional<double> max_range_m;
  double max_range_factor = 1.5;
  /// h_min (eq. 5): clearance above the equivalent height.
  double min_clearance_m = 40.0;
  /// theta_max (eq. 6): largest yaw change between consecutive segments.
  double max_turn_rad = 60.0 * std::numbers::pi / 180.0;
  /// phi_max (eq. 7): largest climb or dive angle of a segment.
  double max_climb_rad = 30.0 * std::numbers::pi / 180.0;
  Ceiling ceiling;
  /// R_s: pop-up threats become known within this horizontal distance.
  double sensor_range_m = 5000.0;
  /// eta, mu of eq. 2: bounds on yaw and pitch rates in the simulation.
  double max_yaw_rate_radps = 0.2;
  double max_pitch_rate_radps = 0.2;

  /// l_max for a mission from start to goal, metres.
  double resolved_max_range_m(const Vec3& start, const Vec3& goal) const {
    return max_range_m ? *max_range_m : max_range_factor * (goal - start).norm();
  }
};

}  // namespace uavplan
