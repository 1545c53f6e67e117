#pragma once
#include <numbers>
#include <optional>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/flyable_path.hpp"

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
  /// SPEC §4.1: no obstacle (building, terrain slope, threat height, no-fly boundary) may
  /// come within this horizontal distance of the path at its altitude band; 0 gives the
  /// paper's pure eq. 5.
  double min_lateral_clearance_m = 20.0;
  /// How far the flown track may stray from the certified path (cross-track, and up or
  /// down), metres. A plan is certified with this added to every distance limit (lateral
  /// margin, h_min, ceiling, no-fly bands); the flown track is then judged with the bare
  /// limits. The simulator's guidance keeps within it (tests/sim).
  double tracking_tolerance_m = 5.0;
  /// Fraction of the yaw and pitch rate limits a certified turn may use; the rest is the
  /// guidance's to correct errors while turning.
  double planning_rate_fraction = 0.8;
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

  /// The radii a certified path is built with: speed over the usable yaw (pitch) rate.
  TurnRadii turn_radii() const noexcept {
    const double f = planning_rate_fraction;
    auto radius = [&](double rate) { return rate > 0.0 ? speed_mps / (rate * f) : 0.0; };
    return {radius(max_yaw_rate_radps), radius(max_pitch_rate_radps)};
  }
  /// Lateral margin a plan is certified with (the map's configuration space for plans).
  double certified_lateral_margin_m() const noexcept { return min_lateral_clearance_m + tracking_tolerance_m; }

  /// l_max for a mission from start to goal, metres.
  double resolved_max_range_m(const Vec3& start, const Vec3& goal) const {
    return max_range_m ? *max_range_m : max_range_factor * (goal - start).norm();
  }
};

}  // namespace uavplan
