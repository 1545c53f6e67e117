#pragma once
#include <optional>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"
#include "uavplan/vehicle/violation.hpp"

namespace uavplan {

struct ValidatorOptions {
  /// Clearance, no-fly zones and ceiling are sampled along every segment at no more than
  /// this fraction of the map resolution.
  double sample_fraction_of_resolution = 0.25;
};

/// The single source of truth for SPEC §4. validate() checks a whole trajectory; the
/// smaller checks are the same code, exposed so planners prune with exactly the rules
/// that will judge them.
class TrajectoryValidator {
 public:
  TrajectoryValidator(const MapQuery& map, const VehicleLimits& limits,
                      ValidatorOptions options = {});

  /// Every violation of the trajectory. max_range_m: l_max to check against (eq. 4);
  /// nullopt skips the range check (a local detour is judged as part of a whole).
  /// last_leg_may_be_short: eq. 3 exempts the final segment.
  ValidationReport validate(std::span<const Vec3> points, std::optional<double> max_range_m,
                            bool last_leg_may_be_short = true) const;

  /// A point inside the map, finite, clear of ground by h_min, outside every no-fly
  /// zone and below the ceiling.
  bool point_ok(const Vec3& p) const;
  /// point_ok at every sample along the segment (both ends included).
  bool segment_ok(const Vec3& a, const Vec3& b) const;
  /// Eq. 6 at b for the path a -> b -> c.
  bool turn_ok(const Vec3& a, const Vec3& b, const Vec3& c) const;
  /// Eq. 7 for the segment a -> b.
  bool climb_ok(const Vec3& a, const Vec3& b) const;

  /// Yaw change at b, radians in [0, pi] (0 if a horizontal projection is degenerate).
  static double turn_angle_rad(const Vec3& a, const Vec3& b, const Vec3& c) noexcept;
  /// Climb angle of a segment, radians in [0, pi/2].
  static double climb_angle_rad(const Vec3& a, const Vec3& b) noexcept;

  /// Sampling step used along segments, metres.
  double sample_step_m() const noexcept { return step_m_; }
  const MapQuery& map() const noexcept { return map_; }
  const VehicleLimits& limits() const noexcept { return limits_; }

 private:
  void check_segment(const Vec3& a, const Vec3& b, std::size_t index,
                     ValidationReport& report) const;

  const MapQuery& map_;
  VehicleLimits limits_;
  double step_m_;
};

}  // namespace uavplan
