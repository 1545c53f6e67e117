#pragma once
// A judge of flown tracks for tests, with arithmetic of its own (issue 31, item 1): the
// analytic ground of eqs. 8-9 and the threat field of eqs. 10-11 evaluated from the
// scenario's coefficients at the point (never the planning grid), buildings and no-fly
// zones as exact shapes (nonzero winding, distances to their edges), every pop-up event
// from its appear time whether the vehicle knew of it or not. It never calls the library's
// validator, map or path code, so a test that asks it whether a flight was safe does not
// ask the code under test.
//
// Limits measured (SPEC §4, §4.1, with the bare limits: no tracking allowance):
// h_min over the ground, the threat field and roofs; the lateral margin to walls, to
// ground or field standing above (z - h_min), and to zones in their band; zones; the
// ceiling (above the datum, or above the analytic ground); the map's bounds; the range.
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan::test_support {

struct JudgeOptions {
  /// The track is sampled along its polyline at this spacing, metres.
  double spacing_m = 2.0;
  /// Shortfalls smaller than this are not violations (the map's own stated bounds:
  /// eq. 11's field below 0.5 m is not represented), metres.
  double tolerance_m = 0.5;
  /// Azimuth spacing of the discs sampled for the lateral margin to ground and field.
  double disc_spacing_m = 2.0;
};

/// The worst of one kind of limit over the track (amount > 0 breaks it).
struct JudgeWorst {
  double amount_m = -std::numeric_limits<double>::infinity();
  double t_s = 0.0;
  Vec3 where = Vec3::Zero();
  std::string what;  ///< the feature (zone, building) or the limit
};

struct JudgeReport {
  /// h_min minus the clearance over ground, field and roofs (positive: below h_min).
  JudgeWorst below_clearance;
  /// Lateral margin minus the distance to the nearest wall, ground or field above
  /// z - h_min (positive: inside the margin).
  JudgeWorst lateral;
  /// Depth into a zone's footprint in its band (positive: inside), and into its margin.
  JudgeWorst zone_depth;
  JudgeWorst zone_margin;
  JudgeWorst above_ceiling;
  JudgeWorst out_of_bounds;
  double length_m = 0.0;
  double max_range_m = 0.0;
  /// Lowest clearance over the analytic floor (ground, field, roofs) seen, metres.
  double min_clearance_m = std::numeric_limits<double>::infinity();

  bool safe(double tolerance_m) const noexcept;
  /// Every limit broken by more than the tolerance, in words (empty when safe).
  std::string describe(double tolerance_m) const;
};

/// Judges the track points (with their times, the same count) against the scenario.
/// `max_range_m`: eq. 4's l_max of the mission (<= 0: not checked).
JudgeReport judge_independently(const Scenario& scenario, std::span<const Vec3> points, std::span<const double> times_s,
                                double max_range_m, const JudgeOptions& options = {});

/// The judge's own ground: max(eq. 8, the sum of eq. 9's peaks), metres.
double analytic_ground_m(const Scenario& scenario, double x_m, double y_m);
/// The judge's own field: the sum of eq. 10 over the static threats and the threat events
/// appeared by t (eq. 11), metres.
double analytic_threat_field_m(const Scenario& scenario, double x_m, double y_m, double t_s);
/// Nonzero winding: a ring listed twice, or a pentagram, encloses its inside.
bool encloses(std::span<const Vec2> ring, const Vec2& p);
/// Distance from p to the ring's edges, metres.
double distance_to_ring_m(std::span<const Vec2> ring, const Vec2& p);

}  // namespace uavplan::test_support
