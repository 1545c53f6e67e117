#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/path_piece.hpp"

namespace uavplan {

/// The radii a flyable path is built with (SPEC §4.1), metres: horizontal turns are arcs
/// of horizontal_m (speed / yaw rate), pitch transitions are parabolas whose curvature is
/// at most 1 / vertical_m (speed / pitch rate).
struct TurnRadii {
  double horizontal_m = 0.0;
  double vertical_m = 0.0;
};

/// What the vehicle flies along a polyline of waypoints: legs joined at every inner
/// waypoint by a horizontal fillet (a circular arc tangent to both legs) and a vertical
/// parabolic transition between the two legs' grades. Start and goal have neither: the
/// vehicle is on the first leg's line at the start and on the last leg's at the goal.
///
/// Along each leg, positions are measured by the horizontal distance sigma of the
/// polyline; a fillet at waypoint i spans sigma_i +- tangent_m[i] and is traversed
/// linearly in sigma, a transition spans sigma_i +- transition_m[i]. A leg holds its
/// fillets (and its transitions) when the two extents at its ends fit in its horizontal
/// length; when they do not, they are shrunk to fit (a tighter turn than the vehicle can
/// fly) and the shortfall is recorded for the validator to report.
struct FlyablePath {
  std::vector<Vec3> waypoints;
  std::vector<PathPiece> pieces;
  /// 3D arc length at the start of each piece, metres; size pieces + 1.
  std::vector<double> piece_start_m;
  /// Per waypoint: fillet tangent length and half-length of the pitch transition, both
  /// horizontal along the legs, metres (0 at the ends and where nothing turns).
  std::vector<double> tangent_m;
  std::vector<double> transition_m;
  /// Per leg: how much longer (horizontally) it would have to be to hold its fillets, and
  /// its pitch transitions; 0 when they fit.
  std::vector<double> turn_shortfall_m;
  std::vector<double> pitch_shortfall_m;

  bool empty() const noexcept { return pieces.empty(); }
  double length_m() const noexcept { return piece_start_m.empty() ? 0.0 : piece_start_m.back(); }
  /// Position at 3D arc length s (clamped to the path); the piece parameter is taken
  /// proportional to length within a piece.
  Vec3 at_length(double s_m) const noexcept;
  /// Points along the path no more than max_step_m apart (piece ends always included),
  /// for consumers that need a polyline: CSV, mission densification, figures. Throws
  /// InputError (field "waypoints") past max_densified_points, before allocating.
  std::vector<Vec3> densify(double max_step_m) const;
  /// 1e7 points (240 MB): 100,000 km at the 10 m step of the mission files.
  static constexpr double max_densified_points = 1.0e7;
};

/// Builds the flyable path of a waypoint polyline. Waypoints need not be distinct; a
/// leg without horizontal extent becomes a vertical piece (which the climb check
/// rejects).
FlyablePath make_flyable_path(std::span<const Vec3> waypoints, const TurnRadii& radii);

/// The polyline itself as pieces (no fillets, no transitions): for flown tracks, whose
/// samples are already what the vehicle flew.
FlyablePath make_polyline_path(std::span<const Vec3> points);

/// Fillet and transition extents at the middle point of a -> b -> c, metres along each
/// leg; what make_flyable_path would use at b.
struct CornerExtent {
  double turn_rad = 0.0;  ///< signed horizontal turn at b (left positive)
  double tangent_m = 0.0;
  double transition_m = 0.0;
  /// tan of half |turn_rad| (capped just short of a reversal), from which tangent_m is
  /// made; 0 when a leg has no horizontal extent.
  double tan_half_turn = 0.0;
  /// How much steeper the fillet's grades are than the legs': it flies their horizontal
  /// 2 tangent_m as an arc of R turn, tan(turn / 2) / (turn / 2) >= 1.
  double speed_factor = 1.0;
};
CornerExtent corner_extent(const Vec3& a, const Vec3& b, const Vec3& c, const TurnRadii& radii) noexcept;

/// Most pieces a three-point path a -> b -> c has (five cuts per leg).
inline constexpr std::size_t max_corner_pieces = 10;
/// The pieces of make_flyable_path({a, b, c}) without allocating: the planners' corner
/// check runs for every child they generate. Returns how many were written.
std::size_t corner_pieces(const Vec3& a, const Vec3& b, const Vec3& c, const TurnRadii& radii,
                          std::span<PathPiece, max_corner_pieces> out) noexcept;

}  // namespace uavplan
