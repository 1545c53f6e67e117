#pragma once
#include <cstddef>
#include <string_view>
#include <vector>

#include "uavplan/core/vec.hpp"

namespace uavplan {

enum class ViolationKind {
  NonFinite,         ///< a coordinate is NaN or infinite
  TooFewPoints,      ///< fewer than two waypoints
  OutOfBounds,       ///< outside the map's horizontal extent
  MinLegLength,      ///< eq. 3
  MaxRange,          ///< eq. 4
  Clearance,         ///< eq. 5: too low over the obstacle directly below
  LateralClearance,  ///< SPEC §4.1: an obstacle closer horizontally than the lateral margin
  Turn,              ///< eq. 6
  Climb,             ///< eq. 7
  NoFlyZone,         ///< inside a no-fly zone
  Ceiling,           ///< above the ceiling
  TurnRadius,        ///< SPEC §4.1: a leg too short to hold the turn fillets at its ends
  PitchRadius,       ///< SPEC §4.1: a leg too short to hold its pitch transitions
  // A flown track's dynamics (eq. 2; vehicle/flown_dynamics.hpp):
  TimeOrder,  ///< a sample's time not after the one before (amount: by how much, s)
  Speed,      ///< speed between samples off the vehicle's (amount: m/s off the band)
  TurnRate,   ///< yaw rate over the limit (amount: rad/s over it)
  PitchRate,  ///< pitch (flight-path angle) rate over the limit (amount: rad/s over it)
  Tracking,   ///< farther from the certified path than the tracking tolerance (m over)
};

std::string_view to_string(ViolationKind kind) noexcept;

/// One broken constraint: which, on which segment (index of its first waypoint; for a
/// turn, the waypoint where it turns), where, and by how much in the constraint's unit
/// (metres for lengths, clearance and altitude; radians for angles).
struct Violation {
  ViolationKind kind;
  std::size_t segment = 0;
  Vec3 where = Vec3::Zero();
  double amount = 0.0;
};

/// The validator's verdict on a whole trajectory.
struct ValidationReport {
  std::vector<Violation> violations;
  double length_m = 0.0;
  double max_range_m = 0.0;
  /// Smallest height above the configuration-space floor (the equivalent height within
  /// the lateral margin) along the path, metres.
  double min_clearance_m = 0.0;
  /// Set only by TrajectoryValidator::validate: a report nobody filled in (a planner's
  /// early return, say) must never read as feasible.
  bool validated = false;

  bool feasible() const noexcept { return validated && violations.empty(); }
  std::size_t count(ViolationKind kind) const noexcept;
};

}  // namespace uavplan
