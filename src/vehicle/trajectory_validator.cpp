#include "uavplan/vehicle/trajectory_validator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "uavplan/map/no_fly_zone.hpp"
#include "uavplan/map/shape_intervals.hpp"

namespace uavplan {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
// Coordinates beyond this are reported as out of bounds without building any geometry:
// no map reaches that far, and squares of such numbers overflow.
constexpr double max_coordinate_m = 1e9;

double outside_distance_m(const MapBounds& b, const MapBounds& box) noexcept {
  const double dx = std::max({b.x_min_m - box.x_min_m, 0.0, box.x_max_m - b.x_max_m});
  const double dy = std::max({b.y_min_m - box.y_min_m, 0.0, box.y_max_m - b.y_max_m});
  return std::hypot(dx, dy);
}

/// Where a piece first leaves the box: the start when it begins outside, else the
/// boundary crossing after the first sample outside (65 samples, then bisection to a
/// micrometre of u), the end if it never does.
Vec3 first_exit(const PathPiece& piece, const MapBounds& b) noexcept {
  const auto inside = [&](double u) {
    const Vec2 h = piece.horizontal_at(u);
    return b.contains(h.x(), h.y());
  };
  if (!inside(0.0)) return piece.at(0.0);
  constexpr int samples = 64;
  for (int k = 1; k <= samples; ++k) {
    double hi = double(k) / samples;
    if (inside(hi)) continue;
    double lo = double(k - 1) / samples;
    for (int i = 0; i < 40 && hi - lo > 1e-6; ++i) {
      const double mid = 0.5 * (lo + hi);
      (inside(mid) ? lo : hi) = mid;
    }
    return piece.at(hi);
  }
  return piece.at(1.0);
}

bool finite_piece(const PathPiece& p) noexcept {
  return p.from.allFinite() && p.to.allFinite() && p.centre.allFinite() && std::isfinite(p.z.c0) &&
         std::isfinite(p.z.c1) && std::isfinite(p.z.c2) && std::isfinite(p.radius_m) &&
         std::isfinite(p.start_angle_rad) && std::isfinite(p.sweep_rad);
}

/// Largest |climb angle| on a piece: the grade is linear in u, so its ends bound it.
double piece_climb_rad(const PathPiece& p) noexcept {
  return std::atan(std::max(std::abs(p.grade_at(0.0)), std::abs(p.grade_at(1.0))));
}

/// Where, along a piece, it is inside the zone (grown by the margin) at an altitude
/// inside the zone's band (widened by the allowance). Returns the horizontal length of
/// that stretch (0: no conflict) and its middle.
double zone_conflict(const PathPiece& piece, const NoFlyZone& zone, double margin_m, double allowance_m,
                     double& u_mid) {
  PieceIntervals near;
  if (zone.shape == NoFlyZone::Shape::Circle) {
    intervals_in_circle(piece, zone.centre, zone.radius_m + margin_m, near);
  } else {
    intervals_near_polygon(piece, zone.polygon, margin_m, near);
  }
  const double lo = zone.floor_m - allowance_m;
  const double hi = zone.ceiling_m + allowance_m;
  double length = 0.0;
  for (const auto& [u0, u1] : near) {
    double z_min, z_max;
    piece.z.range(u0, u1, z_min, z_max);
    // The altitude is continuous: it meets the band iff its range on the stretch does.
    if (z_max < lo || z_min > hi) continue;
    const double stretch = (u1 - u0) * piece.horizontal_length_m;
    if (length == 0.0 || stretch > length) u_mid = 0.5 * (u0 + u1);
    length += std::max(stretch, 1e-9);
  }
  return length;
}

/// Merges the violations of one kind on consecutive pieces into one, at the worst piece;
/// its amount is the worst piece's, or, for a length (`accumulate`: how far flown inside a
/// zone), the sum over the stretch.
struct Stretch {
  ViolationKind kind;
  bool accumulate = false;
  /// Report where the stretch begins (the first exit from the map) rather than where it
  /// is worst, with the worst amount.
  bool where_it_begins = false;
  bool active = false;
  Violation worst{};
  double best_piece = 0.0;

  void observe(bool violated, double amount, const Vec3& where, std::size_t leg, std::vector<Violation>& out) {
    if (!violated) {
      flush(out);
      return;
    }
    const double total = accumulate && active ? worst.amount + amount : amount;
    if (!active || amount > best_piece) {
      const bool keep = active && where_it_begins;
      worst = Violation{keep ? worst.kind : kind, keep ? worst.segment : leg, keep ? worst.where : where, total};
      best_piece = amount;
    } else if (accumulate) {
      worst.amount = total;
    }
    active = true;
  }
  void flush(std::vector<Violation>& out) {
    if (active) out.push_back(worst);
    active = false;
  }
};

}  // namespace

double TrajectoryValidator::required_lateral_margin_m(const VehicleLimits& limits, PathModel model) noexcept {
  return limits.min_lateral_clearance_m + (model == PathModel::Flyable ? limits.tracking_tolerance_m : 0.0);
}

TrajectoryValidator::TrajectoryValidator(const MapQuery& map, const VehicleLimits& limits, ValidatorOptions options)
    : map_(map), limits_(limits), model_(options.path_model) {
  const double need = required_lateral_margin_m(limits, model_);
  if (!(std::abs(map.lateral_margin_m() - need) <= 1e-9)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the map is inflated by a lateral margin of %.3f m but this validator needs "
                  "%.3f m (vehicle min_lateral_clearance_m%s): build the map with that margin",
                  map.lateral_margin_m(), need, model_ == PathModel::Flyable ? " + tracking_tolerance_m" : "");
    throw std::invalid_argument(buf);
  }
  allowance_m_ = model_ == PathModel::Flyable ? limits.tracking_tolerance_m : 0.0;
  clearance_m_ = limits.min_clearance_m + allowance_m_;
  // A plan keeps the tracking tolerance from the map's edge as from everything else: the
  // vehicle flies within it of the plan, and a plan along the edge had its flown track
  // leave the map by centimetres (three flights of the mountain campaign with SHADE).
  const MapBounds& b = map.bounds();
  flyable_bounds_ = {b.x_min_m + allowance_m_, b.x_max_m - allowance_m_, b.y_min_m + allowance_m_,
                     b.y_max_m - allowance_m_};
  radii_ = model_ == PathModel::Flyable ? limits.turn_radii() : TurnRadii{};
  // Where tan is monotone and finite; elsewhere the uncut corner test is not used.
  const double climb_limit = limits.max_climb_rad + angle_tolerance_rad;
  climb_tan_limit_ = climb_limit > 0.0 && climb_limit < 1.5 ? std::tan(climb_limit) * (1.0 - 1e-12) : 0.0;
}

FlyablePath TrajectoryValidator::path_of(std::span<const Vec3> points) const {
  return model_ == PathModel::Flyable ? make_flyable_path(points, radii_) : make_polyline_path(points);
}

double TrajectoryValidator::turn_angle_rad(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  const Vec2 u = horizontal(b) - horizontal(a);
  const Vec2 v = horizontal(c) - horizontal(b);
  const double nu = u.norm();
  const double nv = v.norm();
  if (nu < 1e-12 || nv < 1e-12) return 0.0;
  const double cross = u.x() * v.y() - u.y() * v.x();
  return std::abs(std::atan2(cross, u.dot(v)));
}

double TrajectoryValidator::climb_angle_rad(const Vec3& a, const Vec3& b) noexcept {
  const double horiz = (horizontal(b) - horizontal(a)).norm();
  return std::atan2(std::abs(b.z() - a.z()), horiz);
}

bool TrajectoryValidator::turn_ok(const Vec3& a, const Vec3& b, const Vec3& c) const {
  return turn_angle_rad(a, b, c) <= limits_.max_turn_rad + angle_tolerance_rad;
}

bool TrajectoryValidator::climb_ok(const Vec3& a, const Vec3& b) const {
  return climb_angle_rad(a, b) <= limits_.max_climb_rad + angle_tolerance_rad;
}

bool TrajectoryValidator::point_ok(const Vec3& p) const {
  if (!p.allFinite() || !flyable_bounds_.contains(p.x(), p.y())) return false;
  // The rules in order of cost (the verdict is their conjunction): a third of a search's
  // children are above a datum ceiling, known without a map query.
  const double ceiling = limits_.ceiling.value_m - allowance_m_ + length_tolerance_m;
  if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum && p.z() > ceiling) return false;
  // Written so that a NaN height (a broken map source) counts as a violation, not as clear.
  if (!map_.floor_clears(p.x(), p.y(), p.z(), clearance_m_ - length_tolerance_m)) return false;
  if (map_.no_fly_zone_at(p, allowance_m_) != nullptr) return false;
  if (limits_.ceiling.reference == Ceiling::Reference::AboveGround &&
      !(p.z() - map_.low_ground_height_m(p.x(), p.y()) <= ceiling)) {
    return false;
  }
  return true;
}

bool TrajectoryValidator::segment_ok(const Vec3& a, const Vec3& b) const { return piece_ok(PathPiece::line(a, b, 0)); }

bool TrajectoryValidator::piece_ok(const PathPiece& piece) const {
  if (!finite_piece(piece)) return false;
  if (outside_distance_m(flyable_bounds_, piece.horizontal_bounds()) > 0.0) return false;
  PieceQuery q;
  q.decide_at = length_tolerance_m - clearance_m_;
  if (map_.max_floor_excess(piece, q).value > q.decide_at) return false;
  const double ceiling = limits_.ceiling.value_m - allowance_m_ + length_tolerance_m;
  if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum) {
    double z_min, z_max;
    piece.z.range(0.0, 1.0, z_min, z_max);
    if (z_max > ceiling) return false;
  } else if (limits_.ceiling.reference == Ceiling::Reference::AboveGround) {
    q.decide_at = ceiling;
    if (map_.max_height_above_ground(piece, q).value > ceiling) return false;
  }
  double u_mid = 0.0;
  for (const NoFlyZone& zone : map_.no_fly_zones()) {
    if (zone_conflict(piece, zone, map_.lateral_margin_m(), allowance_m_, u_mid) > 0.0) return false;
  }
  return true;
}

bool TrajectoryValidator::corner_ok(const Vec3& a, const Vec3& b, const Vec3& c) const {
  if (model_ == PathModel::Polyline) return turn_ok(a, b, c);
  const CornerExtent e = corner_extent(a, b, c, radii_);
  const double leg_in = (horizontal(b) - horizontal(a)).norm();
  const double leg_out = (horizontal(c) - horizontal(b)).norm();
  // corner_extent's turn is turn_angle_rad's (the same atan2) wherever both legs have a
  // horizontal direction; it is 0 below 1e-9 m, where turn_angle_rad still measures.
  const double turn = leg_in >= 1e-9 && leg_out >= 1e-9 ? std::abs(e.turn_rad) : turn_angle_rad(a, b, c);
  if (!(turn <= limits_.max_turn_rad + angle_tolerance_rad)) return false;
  if (e.tangent_m <= 0.0 && e.transition_m <= 0.0) return true;
  const double half_in = 0.5 * leg_in + length_tolerance_m;
  const double half_out = 0.5 * leg_out + length_tolerance_m;
  if (std::max(e.tangent_m, e.transition_m) > std::min(half_in, half_out)) return false;
  // Most corners are clear at once: decided on bounds of the pieces, before they are cut.
  if (corner_clear_uncut(a, b, c, e, leg_in, leg_out)) return true;
  std::array<PathPiece, max_corner_pieces> pieces;
  const std::size_t count = corner_pieces(0.5 * (a + b), b, 0.5 * (b + c), radii_, pieces);
  const double climb_limit = limits_.max_climb_rad + angle_tolerance_rad;
  // Straight pieces at the leg's own grade lie on the legs, which segment_ok judges.
  auto judged = [&pieces](std::size_t k) { return pieces[k].is_arc() || pieces[k].z.c2 != 0.0; };
  double z_low = inf, z_high = -inf;
  bool finite = true;
  for (std::size_t k = 0; k < count; ++k) {
    if (!judged(k)) continue;
    const PathPiece& p = pieces[k];
    if (piece_climb_rad(p) > climb_limit) return false;
    finite = finite && finite_piece(p);
    double lo, hi;
    p.z.range(0.0, 1.0, lo, hi);
    z_low = std::min(z_low, lo), z_high = std::max(z_high, hi);
  }
  if (finite && corner_clear_at_once(a, b, c, z_low, z_high)) return true;
  for (std::size_t k = 0; k < count; ++k) {
    if (judged(k) && !piece_ok(pieces[k])) return false;
  }
  return true;
}

bool TrajectoryValidator::corner_clear_uncut(const Vec3& a, const Vec3& b, const Vec3& c, const CornerExtent& e,
                                             double leg_in, double leg_out) const {
  if (!(a.allFinite() && b.allFinite() && c.allFinite() && std::isfinite(e.tangent_m) &&
        std::isfinite(e.transition_m) && climb_tan_limit_ > 0.0)) {
    return false;
  }
  // The pieces' altitude follows the legs between the half legs' ends and b, and the
  // pitch transition is a parabola tangent to both (a quadratic Bezier with b's altitude
  // as its middle control point), so every piece lies within the three altitudes. The
  // grade is the legs' between them, on the arc steeper by the speed factor
  // tan(turn / 2) / (turn / 2). The bounds are widened by far more than their rounding, so
  // whenever the cut pieces would pass at once, so do these (never the converse).
  const double z_mid_in = 0.5 * (a.z() + b.z()), z_mid_out = 0.5 * (b.z() + c.z());
  const double z_low = std::min({z_mid_in, b.z(), z_mid_out}), z_high = std::max({z_mid_in, b.z(), z_mid_out});
  const double rounding = 1e-9 * (1.0 + std::max(std::abs(z_low), std::abs(z_high)));
  const double grade = std::max(std::abs(b.z() - a.z()) / leg_in, std::abs(c.z() - b.z()) / leg_out);
  if (!(grade * e.speed_factor * (1.0 + 1e-6) <= climb_tan_limit_)) return false;
  return corner_clear_at_once(a, b, c, z_low - rounding, z_high + rounding);
}

bool TrajectoryValidator::corner_clear_at_once(const Vec3& a, const Vec3& b, const Vec3& c, double z_low,
                                               double z_high) const {
  if (!(z_low <= z_high)) return z_low == inf;  // no piece to judge
  // The pieces run along the legs and round an arc tangent to both, so over the triangle
  // of the half legs' ends and b (grown by a metre for the tangent's length tolerance).
  const Vec2 p = 0.5 * (horizontal(a) + horizontal(b)), q = horizontal(b), r = 0.5 * (horizontal(b) + horizontal(c));
  constexpr double grow_m = 1.0;
  const MapBounds box = MapBounds{std::min({p.x(), q.x(), r.x()}), std::max({p.x(), q.x(), r.x()}),
                                  std::min({p.y(), q.y(), r.y()}), std::max({p.y(), q.y(), r.y()})}
                            .grown(grow_m);
  if (outside_distance_m(flyable_bounds_, box) > 0.0) return false;
  if (limits_.ceiling.reference == Ceiling::Reference::AboveGround) return false;
  if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum &&
      z_high > limits_.ceiling.value_m - allowance_m_ + length_tolerance_m) {
    return false;
  }
  const double reach_m = map_.lateral_margin_m() + grow_m;
  for (const NoFlyZone& zone : map_.no_fly_zones()) {
    if (zone.footprint_bounds().grown(reach_m).overlaps(box)) return false;
  }
  // piece_ok's floor test is max_floor_excess <= tolerance - clearance, where an arc's
  // excess may be bounded up to its tolerance above the truth: with twice that to spare,
  // every piece passes it, so the answer is the one the pieces would give.
  const double decide_at = length_tolerance_m - clearance_m_ - 2.0 * PieceQuery::arc_tolerance_m;
  return map_.floor_upper_bound_m(box) - z_low <= decide_at;
}

namespace {

ValidationScope whole_plan(std::optional<double> max_range_m) {
  ValidationScope scope;
  scope.max_range_m = max_range_m;
  return scope;
}

}  // namespace

ValidationReport TrajectoryValidator::validate(std::span<const Vec3> points, std::optional<double> max_range_m) const {
  return judge(points, whole_plan(max_range_m), false);
}

ValidationReport TrajectoryValidator::validate(std::span<const Vec3> points, const ValidationScope& scope) const {
  return judge(points, scope, false);
}

ValidationReport TrajectoryValidator::screen(std::span<const Vec3> points, std::optional<double> max_range_m) const {
  return judge(points, whole_plan(max_range_m), true);
}

ValidationReport TrajectoryValidator::screen(std::span<const Vec3> points, const ValidationScope& scope) const {
  return judge(points, scope, true);
}

ValidationReport TrajectoryValidator::judge(std::span<const Vec3> points, const ValidationScope& scope,
                                            bool screening) const {
  for (const Vec3& p : points) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > max_coordinate_m) {
      // No geometry to build; report the bad coordinates alone.
      ValidationReport report;
      report.validated = true;
      report.max_range_m = scope.max_range_m.value_or(inf);
      for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3& q = points[i];
        if (!q.allFinite()) {
          report.violations.push_back({ViolationKind::NonFinite, i, q, 0.0});
        } else if (q.cwiseAbs().maxCoeff() > max_coordinate_m) {
          const MapBounds& b = flyable_bounds_;
          const double dx = std::max({b.x_min_m - q.x(), 0.0, q.x() - b.x_max_m});
          const double dy = std::max({b.y_min_m - q.y(), 0.0, q.y() - b.y_max_m});
          report.violations.push_back({ViolationKind::OutOfBounds, i, q, std::hypot(dx, dy)});
        }
      }
      return report;
    }
  }
  return judge(path_of(points), scope, screening);
}

ValidationReport TrajectoryValidator::validate(const FlyablePath& path, std::optional<double> max_range_m) const {
  return judge(path, whole_plan(max_range_m), false);
}

ValidationReport TrajectoryValidator::validate(const FlyablePath& path, const ValidationScope& scope) const {
  return judge(path, scope, false);
}

ValidationReport TrajectoryValidator::judge(const FlyablePath& path, const ValidationScope& scope,
                                            bool screening) const {
  const std::optional<double>& max_range_m = scope.max_range_m;
  ValidationReport report;
  report.validated = true;
  report.min_clearance_m = inf;
  report.max_range_m = max_range_m.value_or(inf);
  auto& out = report.violations;
  const std::vector<Vec3>& points = path.waypoints;
  if (points.size() < 2) {
    out.push_back(
        {ViolationKind::TooFewPoints, 0, points.empty() ? Vec3::Zero() : points.front(), double(points.size())});
    return report;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) out.push_back({ViolationKind::NonFinite, i, points[i], 0.0});
  }
  if (!out.empty()) return report;

  const std::size_t legs = points.size() - 1;
  for (std::size_t i = 0; i < legs; ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points[i + 1];
    const double len = (b - a).norm();
    const bool exempt = (scope.last_leg_may_be_short && i + 1 == legs) || (scope.first_leg_may_be_short && i == 0);
    if (!exempt && len + length_tolerance_m < limits_.min_leg_length_m) {
      out.push_back({ViolationKind::MinLegLength, i, a, limits_.min_leg_length_m - len});
    }
    if (i > 0) {
      const double turn = turn_angle_rad(points[i - 1], a, b);
      if (turn > limits_.max_turn_rad + angle_tolerance_rad) {
        out.push_back({ViolationKind::Turn, i, a, turn - limits_.max_turn_rad});
      }
    }
    if (i < path.turn_shortfall_m.size() && path.turn_shortfall_m[i] > length_tolerance_m) {
      out.push_back({ViolationKind::TurnRadius, i, a, path.turn_shortfall_m[i]});
    }
    if (i < path.pitch_shortfall_m.size() && path.pitch_shortfall_m[i] > length_tolerance_m) {
      out.push_back({ViolationKind::PitchRadius, i, a, path.pitch_shortfall_m[i]});
    }
  }
  if (screening && !out.empty()) return report;
  check_pieces(path, 0.0, report, screening);
  report.length_m = path.length_m();
  if (max_range_m && report.length_m > *max_range_m + length_tolerance_m) {
    out.push_back({ViolationKind::MaxRange, legs - 1, points.back(), report.length_m - *max_range_m});
  }
  return report;
}

ValidationReport TrajectoryValidator::check_safety(const FlyablePath& path, double from_m) const {
  ValidationReport report;
  report.validated = true;
  report.min_clearance_m = inf;
  report.max_range_m = inf;
  if (path.pieces.empty()) {
    report.violations.push_back({ViolationKind::TooFewPoints, 0,
                                 path.waypoints.empty() ? Vec3::Zero() : path.waypoints.front(),
                                 double(path.waypoints.size())});
    return report;
  }
  check_pieces(path, from_m, report, false);
  report.length_m = std::max(0.0, path.length_m() - from_m);
  return report;
}

void TrajectoryValidator::check_pieces(const FlyablePath& path, double from_m, ValidationReport& report,
                                       bool screening) const {
  Stretch bounds{ViolationKind::OutOfBounds, false, true};
  Stretch clearance{ViolationKind::Clearance};
  Stretch lateral{ViolationKind::LateralClearance};
  Stretch zone{ViolationKind::NoFlyZone, true};
  Stretch ceiling{ViolationKind::Ceiling};
  Stretch climb_stretch{ViolationKind::Climb};
  auto& out = report.violations;
  PieceQuery precise;
  precise.precise = true;
  const double margin = map_.lateral_margin_m();
  const double ceiling_m = limits_.ceiling.value_m - allowance_m_;

  for (std::size_t k = 0; k < path.pieces.size(); ++k) {
    const double s0 = path.piece_start_m[k];
    const double s1 = path.piece_start_m[k + 1];
    if (s1 <= from_m && k + 1 < path.pieces.size()) continue;
    PathPiece piece = path.pieces[k];
    if (from_m > s0 && s1 > s0) piece = piece.sub_piece(std::min((from_m - s0) / (s1 - s0), 1.0), 1.0);
    const std::size_t leg = piece.leg;

    const MapBounds box = piece.horizontal_bounds();
    const double outside = outside_distance_m(flyable_bounds_, box);
    bounds.observe(outside > 0.0, outside, outside > 0.0 ? first_exit(piece, flyable_bounds_) : piece.at(0.5), leg,
                   out);

    const PieceExtremum floor = map_.max_floor_excess(piece, precise);
    const double gap = -floor.value;
    report.min_clearance_m = std::min(report.min_clearance_m, gap);
    const double deficit = clearance_m_ - gap;
    bool vertical = false, sideways = false;
    double vertical_amount = 0.0, lateral_amount = 0.0;
    Vec3 vertical_at = piece.at(floor.u), lateral_at = vertical_at;
    if (!(deficit <= length_tolerance_m)) {
      // Too low over what is directly below (eq. 5), or only too close sideways (§4.1).
      // A NaN height (a broken map source) is a violation of unknown size, never "clear".
      const PieceExtremum below = map_.max_obstacle_excess(piece, precise);
      const double vertical_deficit = clearance_m_ + below.value;
      if (std::isnan(deficit) || !(vertical_deficit <= length_tolerance_m)) {
        vertical = true;
        vertical_amount = std::isnan(vertical_deficit) ? inf : vertical_deficit;
        vertical_at = piece.at(below.u);
      } else {
        sideways = true;
        // A screen needs the verdict only, not how far in the obstacle comes (the dearest
        // part of judging a violating path: a ring search round 100-odd points).
        lateral_amount = screening ? margin : lateral_intrusion(piece, margin, lateral_at);
      }
    }
    clearance.observe(vertical, vertical_amount, vertical_at, leg, out);
    lateral.observe(sideways, lateral_amount, lateral_at, leg, out);

    const double climb = piece_climb_rad(piece);
    climb_stretch.observe(climb > limits_.max_climb_rad + angle_tolerance_rad, climb - limits_.max_climb_rad,
                          piece.at(0.0), leg, out);

    double in_zone = 0.0;
    double zone_u = 0.5;
    for (const NoFlyZone& z : map_.no_fly_zones()) {
      double u = 0.5;
      const double len = zone_conflict(piece, z, margin, allowance_m_, u);
      if (len > in_zone) {
        in_zone = len;
        zone_u = u;
      }
    }
    zone.observe(in_zone > 0.0, in_zone, piece.at(zone_u), leg, out);

    double excess = -inf;
    double excess_u = 0.0;
    if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum) {
      double z_min, z_max;
      piece.z.range(0.0, 1.0, z_min, z_max);
      excess = z_max - ceiling_m;
      excess_u = piece.z.at(1.0) >= piece.z.at(0.0) ? 1.0 : 0.0;
      if (piece.z.c2 < 0.0) {
        const double v = -piece.z.c1 / (2.0 * piece.z.c2);
        if (v > 0.0 && v < 1.0) excess_u = v;
      }
    } else if (limits_.ceiling.reference == Ceiling::Reference::AboveGround) {
      const PieceExtremum agl = map_.max_height_above_ground(piece, precise);
      excess = agl.value - ceiling_m;
      excess_u = agl.u;
    }
    ceiling.observe(excess > length_tolerance_m, excess, piece.at(excess_u), leg, out);
    if (screening && (bounds.active || clearance.active || lateral.active || zone.active || ceiling.active ||
                      climb_stretch.active)) {
      break;  // the verdict is settled
    }
  }
  bounds.flush(out);
  clearance.flush(out);
  lateral.flush(out);
  zone.flush(out);
  ceiling.flush(out);
  climb_stretch.flush(out);
}

double TrajectoryValidator::lateral_intrusion(const PathPiece& piece, double margin, Vec3& where) const {
  // How far inside the margin the nearest obstacle above the vehicle's clearance level
  // comes along the piece: sampled, then refined round the closest sample. A report, not
  // the check (which is exact).
  constexpr int samples = 64;
  auto distance = [&](double u) {
    const Vec3 p = piece.at(u);
    return map_.obstacle_distance_m(p, p.z() - clearance_m_, margin);
  };
  double best_u = 0.0, best = inf;
  for (int k = 0; k <= samples; ++k) {
    const double u = double(k) / samples;
    const double d = distance(u);
    if (d < best) {
      best = d;
      best_u = u;
    }
  }
  double lo = std::max(0.0, best_u - 1.0 / samples), hi = std::min(1.0, best_u + 1.0 / samples);
  for (int k = 0; k < 30; ++k) {
    const double a = lo + (hi - lo) / 3.0, b = hi - (hi - lo) / 3.0;
    if (distance(a) < distance(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  const double mid = 0.5 * (lo + hi);
  if (distance(mid) < best) {
    best = distance(mid);
    best_u = mid;
  }
  where = piece.at(best_u);
  return std::max(margin - best, 1e-3);
}

}  // namespace uavplan
