#pragma once
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"
#include "uavplan/vehicle/violation.hpp"

namespace uavplan {

/// How much a flown track may differ from the vehicle model before it is a violation: a
/// real log's clock and speed are not the simulator's.
struct FlownDynamicsTolerance {
  /// Speed between samples within V x (1 +- this).
  double speed_fraction = 0.1;
  /// Yaw and pitch rates up to the limit x (1 + this), plus a floor for rounding.
  double rate_fraction = 0.05;
  double rate_floor_radps = 1e-6;
  /// A corner at a sample is flyable only if the tightest turn the vehicle can fly (at its
  /// yaw-rate limit) passes within this of it: sparse samples cannot hide an instant turn.
  /// 0: the vehicle's tracking tolerance (a turn at the limit logged at 1 Hz cuts its
  /// corners by about 1.25 m; at 5 s spacing by 35 m, when the polyline no longer stands
  /// for the track it judges).
  double corner_m = 0.0;
};

/// SPEC §4 for what flies (issue 30 item 2): a flown track's samples with their times,
/// against the point-mass model of eq. 2 at constant speed V: time strictly increasing,
/// the speed between samples V, the yaw rate (heading change between consecutive chords
/// over the time between their middles, and the rate a turn needs to pass within the
/// corner tolerance of the corner: R (sec(dpsi / 2) - 1) <= it) and the pitch rate (the
/// same for the chords' flight-path angles) within the vehicle's limits. Each break is a violation at the
/// sample where it happens, with its amount; a stretch of one kind is reported once, at
/// its worst.
std::vector<Violation> check_flown_dynamics(std::span<const Vec3> points, std::span<const double> times_s,
                                            const VehicleLimits& vehicle, const FlownDynamicsTolerance& tolerance = {});

/// The flown samples farther horizontally from the certified path than the vehicle's
/// tracking tolerance: one violation per stretch, at its farthest sample (amount: metres
/// beyond the tolerance). The path is followed in order, searched a window ahead.
std::vector<Violation> check_tracking(std::span<const Vec3> points, const FlyablePath& certified,
                                      const VehicleLimits& vehicle);

}  // namespace uavplan
