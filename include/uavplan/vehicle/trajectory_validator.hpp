#pragma once
#include <optional>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/path/flyable_path.hpp"
#include "uavplan/vehicle/vehicle_limits.hpp"
#include "uavplan/vehicle/violation.hpp"

namespace uavplan {

/// The one set of tolerances every planner and the validator share (SPEC §4.1 "one
/// tolerance"): a value is within its limit when it is no more than this past it.
inline constexpr double length_tolerance_m = 1e-6;
inline constexpr double angle_tolerance_rad = 1e-9;

/// What a list of points stands for.
enum class PathModel {
  /// Waypoints of a plan: certified as the flyable path along them (fillets, pitch
  /// transitions), with the vehicle's tracking tolerance added to every distance limit.
  Flyable,
  /// Samples of a flown track: judged as the polyline through them with the bare limits.
  Polyline,
};

struct ValidatorOptions {
  PathModel path_model = PathModel::Flyable;
};

/// How much of a path a verdict is about. The defaults are a whole plan's: l_max when
/// set, and the final leg exempt from eq. 3 (it ends where the goal is, not a step on).
struct ValidationScope {
  /// l_max to check against (eq. 4); nullopt skips it (a detour judged as part of a whole).
  std::optional<double> max_range_m;
  bool last_leg_may_be_short = true;
  /// The first leg is the remainder of a leg being flown (a detour judged from where the
  /// vehicle is): only its fillet is held to the leg, not l_min.
  bool first_leg_may_be_short = false;

  /// A detour from where the vehicle is, judged on its own.
  static ValidationScope detour(std::optional<double> max_range_m = std::nullopt) {
    ValidationScope s;
    s.max_range_m = max_range_m;
    s.first_leg_may_be_short = true;
    return s;
  }
};

/// The single source of truth for SPEC §4 and §4.1. validate() checks a whole path;
/// the smaller checks are the same code, exposed so planners prune with exactly the rules
/// that will judge them. Every check is exact on the map's geometry (no sampling), see
/// HeightGrid::max_on_piece and shape_intervals.hpp.
///
/// The map must be inflated by required_lateral_margin_m(): the margin lives in the map
/// (configuration space), so planners and the validator read one inflated surface.
class TrajectoryValidator {
 public:
  /// Throws std::invalid_argument when the map's lateral margin is not the one needed.
  TrajectoryValidator(const MapQuery& map, const VehicleLimits& limits, ValidatorOptions options = {});

  /// The lateral margin a map must carry for this path model.
  static double required_lateral_margin_m(const VehicleLimits& limits, PathModel model) noexcept;

  /// The path flown along these points under this validator's model.
  FlyablePath path_of(std::span<const Vec3> points) const;

  /// Every violation of the path along the points, with l_max (eq. 4, on the flown
  /// length) when max_range_m is set; nullopt skips it.
  ValidationReport validate(std::span<const Vec3> points, std::optional<double> max_range_m) const;
  ValidationReport validate(const FlyablePath& path, std::optional<double> max_range_m) const;
  /// The same, judging the path as `scope` says (a detour from where the vehicle is, a
  /// last leg held to l_min).
  ValidationReport validate(std::span<const Vec3> points, const ValidationScope& scope) const;
  ValidationReport validate(const FlyablePath& path, const ValidationScope& scope) const;
  /// validate()'s verdict, found sooner: it stops at the first violation and does not
  /// measure how far inside the margin a lateral intrusion comes. A feasible path gets
  /// validate()'s whole report; an infeasible one at least one violation, whose amount and
  /// place are not for reporting. For choosing among candidates.
  ValidationReport screen(std::span<const Vec3> points, std::optional<double> max_range_m) const;
  ValidationReport screen(std::span<const Vec3> points, const ValidationScope& scope) const;
  /// Only the safety constraints (bounds, clearance, lateral clearance, no-fly zones,
  /// ceiling) of the pieces that end after 3D arc length from_m, clipped there: the rest
  /// of a plan being flown.
  ValidationReport check_safety(const FlyablePath& path, double from_m) const;

  /// A point inside the map, finite, clear of the configuration-space floor by the
  /// required clearance, outside every (buffered) no-fly zone and below the ceiling.
  bool point_ok(const Vec3& p) const;
  /// A straight leg a -> b with linear altitude: the safety constraints along it.
  bool segment_ok(const Vec3& a, const Vec3& b) const;
  /// The safety constraints along one piece.
  bool piece_ok(const PathPiece& piece) const;
  /// Everything at the inner waypoint b of a -> b -> c that the flyable path adds to the
  /// two straight legs: the turn limit (eq. 6), the fillet and pitch transition fitting in
  /// half of each leg (so that any neighbours fit too), and the fillet's and transition's
  /// pieces being safe and within the climb limit. Safe legs plus corner_ok at every inner
  /// waypoint make a path that validate() accepts (apart from eqs. 3 and 4).
  bool corner_ok(const Vec3& a, const Vec3& b, const Vec3& c) const;
  /// Eq. 6 at b for the path a -> b -> c.
  bool turn_ok(const Vec3& a, const Vec3& b, const Vec3& c) const;
  /// Eq. 7 for the segment a -> b.
  bool climb_ok(const Vec3& a, const Vec3& b) const;

  /// Yaw change at b, radians in [0, pi] (0 if a horizontal projection is degenerate).
  static double turn_angle_rad(const Vec3& a, const Vec3& b, const Vec3& c) noexcept;
  /// Climb angle of a segment, radians in [0, pi/2].
  static double climb_angle_rad(const Vec3& a, const Vec3& b) noexcept;

  const MapQuery& map() const noexcept { return map_; }
  const VehicleLimits& limits() const noexcept { return limits_; }
  PathModel path_model() const noexcept { return model_; }
  const TurnRadii& radii() const noexcept { return radii_; }
  /// h_min plus, for plans, the tracking tolerance.
  double required_clearance_m() const noexcept { return clearance_m_; }
  /// Distance allowance added to the ceiling and no-fly bands (the tracking tolerance
  /// for plans, 0 for flown tracks).
  double band_allowance_m() const noexcept { return allowance_m_; }
  /// The map's extent less the band allowance on every side: where a plan's points may be.
  const MapBounds& flyable_bounds() const noexcept { return flyable_bounds_; }

 private:
  ValidationReport judge(std::span<const Vec3> points, const ValidationScope& scope, bool screening) const;
  ValidationReport judge(const FlyablePath& path, const ValidationScope& scope, bool screening) const;
  /// screening: stop at the first violation and leave lateral intrusions unmeasured.
  void check_pieces(const FlyablePath& path, double from_m, ValidationReport& report, bool screening) const;
  /// Whether the corner's judged pieces (altitudes within [z_low, z_high]) all pass
  /// piece_ok, settled with one bound of the floor over the corner's triangle; false
  /// when that cannot tell, and the pieces are then checked one by one.
  bool corner_clear_at_once(const Vec3& a, const Vec3& b, const Vec3& c, double z_low, double z_high) const;
  /// corner_clear_at_once before the corner's pieces are cut, on bounds of their altitude
  /// and grade: true only where the cut pieces would be clear at once.
  bool corner_clear_uncut(const Vec3& a, const Vec3& b, const Vec3& c, const CornerExtent& e, double leg_in,
                          double leg_out) const;
  /// How far inside the lateral margin an obstacle comes along a piece, and where.
  double lateral_intrusion(const PathPiece& piece, double margin, Vec3& where) const;

  const MapQuery& map_;
  VehicleLimits limits_;
  PathModel model_;
  TurnRadii radii_;
  double clearance_m_;
  double allowance_m_;
  double climb_tan_limit_ = 0.0;  ///< tan of the climb limit (with its tolerance), a hair under
  /// The map's extent less the allowance on every side: where a plan may go.
  MapBounds flyable_bounds_;
};

}  // namespace uavplan
