#include "uavplan/vehicle/trajectory_validator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "uavplan/core/trajectory.hpp"

namespace uavplan {

namespace {

// Angles are compared with a little slack so that a path built exactly at a limit (a
// sparse-A* fan edge, say) is not rejected for rounding.
constexpr double angle_slack_rad = 1e-9;
constexpr double length_slack_m = 1e-6;

bool finite(const Vec3& p) noexcept { return p.allFinite(); }

double outside_distance_m(const MapBounds& b, const Vec3& p) noexcept {
  const double dx = std::max({b.x_min_m - p.x(), 0.0, p.x() - b.x_max_m});
  const double dy = std::max({b.y_min_m - p.y(), 0.0, p.y() - b.y_max_m});
  return std::hypot(dx, dy);
}

// No segment inside a map that EquivalentDigitalMap accepts needs more samples than this;
// a longer one leaves the map (reported as out of bounds), so capping keeps an absurd
// coordinate from overflowing the count or sampling for hours.
constexpr double max_samples_per_segment = 1.0e6;

std::size_t sample_count(const Vec3& a, const Vec3& b, double step_m) noexcept {
  const double n = std::ceil((b - a).norm() / step_m);
  return static_cast<std::size_t>(std::min(n, max_samples_per_segment)) + 1;  // both ends
}

/// Tracks one constraint along a segment so each contiguous violating stretch is reported
/// once, at its worst sample.
struct RunTracker {
  ViolationKind kind;
  bool active = false;
  Violation worst{};

  void observe(bool violated, double amount, const Vec3& where, std::size_t segment,
               std::vector<Violation>& out) {
    if (violated) {
      if (!active || amount > worst.amount) worst = Violation{kind, segment, where, amount};
      active = true;
    } else {
      flush(out);
    }
  }
  void flush(std::vector<Violation>& out) {
    if (active) out.push_back(worst);
    active = false;
  }
};

}  // namespace

TrajectoryValidator::TrajectoryValidator(const MapQuery& map, const VehicleLimits& limits,
                                         ValidatorOptions options)
    : map_(map),
      limits_(limits),
      step_m_(map.resolution_m() * options.sample_fraction_of_resolution) {
  if (!(step_m_ > 0.0) || !std::isfinite(step_m_)) {
    throw std::invalid_argument("validator sample step must be positive: check the map resolution "
                                "and sample_fraction_of_resolution");
  }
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
  return turn_angle_rad(a, b, c) <= limits_.max_turn_rad + angle_slack_rad;
}

bool TrajectoryValidator::climb_ok(const Vec3& a, const Vec3& b) const {
  return climb_angle_rad(a, b) <= limits_.max_climb_rad + angle_slack_rad;
}

bool TrajectoryValidator::point_ok(const Vec3& p) const {
  if (!finite(p) || !map_.bounds().contains(p.x(), p.y())) return false;
  // Written so that a NaN height (a broken map source) counts as a violation, not as clear.
  if (!(p.z() - map_.obstacle_height_m(p.x(), p.y()) >= limits_.min_clearance_m)) return false;
  if (map_.no_fly_zone_at(p) != nullptr) return false;
  switch (limits_.ceiling.reference) {
    case Ceiling::Reference::None: break;
    case Ceiling::Reference::AboveDatum:
      if (p.z() > limits_.ceiling.value_m) return false;
      break;
    case Ceiling::Reference::AboveGround:
      if (p.z() - map_.ground_height_m(p.x(), p.y()) > limits_.ceiling.value_m) return false;
      break;
  }
  return true;
}

bool TrajectoryValidator::segment_ok(const Vec3& a, const Vec3& b) const {
  const std::size_t n = sample_count(a, b, step_m_);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = n == 1 ? 0.0 : double(k) / double(n - 1);
    if (!point_ok(a + t * (b - a))) return false;
  }
  return true;
}

void TrajectoryValidator::check_segment(const Vec3& a, const Vec3& b, std::size_t index,
                                        ValidationReport& report) const {
  RunTracker bounds{ViolationKind::OutOfBounds};
  RunTracker clearance{ViolationKind::Clearance};
  RunTracker zone{ViolationKind::NoFlyZone};
  RunTracker ceiling{ViolationKind::Ceiling};
  auto& out = report.violations;
  const std::size_t n = sample_count(a, b, step_m_);
  const double spacing = n > 1 ? (b - a).norm() / double(n - 1) : 0.0;
  double zone_run_m = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = n == 1 ? 0.0 : double(k) / double(n - 1);
    const Vec3 p = a + t * (b - a);
    const double outside = outside_distance_m(map_.bounds(), p);
    bounds.observe(outside > 0.0, outside, p, index, out);

    const double gap = p.z() - map_.obstacle_height_m(p.x(), p.y());
    report.min_clearance_m = std::min(report.min_clearance_m, gap);
    const double deficit = limits_.min_clearance_m - gap;
    // A NaN height (a broken map source) is a violation of unknown size, never "clear".
    const double amount = std::isnan(deficit) ? std::numeric_limits<double>::infinity() : deficit;
    clearance.observe(!(deficit <= 0.0), amount, p, index, out);

    const bool in_zone = map_.no_fly_zone_at(p) != nullptr;
    zone_run_m = in_zone ? zone_run_m + spacing : 0.0;
    zone.observe(in_zone, zone_run_m, p, index, out);

    double excess = 0.0;
    if (limits_.ceiling.reference == Ceiling::Reference::AboveDatum) {
      excess = p.z() - limits_.ceiling.value_m;
    } else if (limits_.ceiling.reference == Ceiling::Reference::AboveGround) {
      excess = p.z() - map_.ground_height_m(p.x(), p.y()) - limits_.ceiling.value_m;
    }
    ceiling.observe(excess > 0.0, excess, p, index, out);
  }
  bounds.flush(out);
  clearance.flush(out);
  zone.flush(out);
  ceiling.flush(out);
}

ValidationReport TrajectoryValidator::validate(std::span<const Vec3> points,
                                               std::optional<double> max_range_m,
                                               bool last_leg_may_be_short) const {
  ValidationReport report;
  report.validated = true;
  report.min_clearance_m = std::numeric_limits<double>::infinity();
  report.max_range_m = max_range_m.value_or(std::numeric_limits<double>::infinity());
  auto& out = report.violations;
  if (points.size() < 2) {
    out.push_back({ViolationKind::TooFewPoints, 0,
                   points.empty() ? Vec3::Zero() : points.front(), double(points.size())});
    return report;
  }
  bool all_finite = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i])) {
      out.push_back({ViolationKind::NonFinite, i, points[i], 0.0});
      all_finite = false;
    }
  }
  if (!all_finite) return report;

  const std::size_t segments = points.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points[i + 1];
    check_segment(a, b, i, report);
    const double len = (b - a).norm();
    const bool exempt = last_leg_may_be_short && i + 1 == segments;
    if (!exempt && len + length_slack_m < limits_.min_leg_length_m) {
      out.push_back({ViolationKind::MinLegLength, i, a, limits_.min_leg_length_m - len});
    }
    const double climb = climb_angle_rad(a, b);
    if (climb > limits_.max_climb_rad + angle_slack_rad) {
      out.push_back({ViolationKind::Climb, i, a, climb - limits_.max_climb_rad});
    }
    if (i > 0) {
      const double turn = turn_angle_rad(points[i - 1], a, b);
      if (turn > limits_.max_turn_rad + angle_slack_rad) {
        out.push_back({ViolationKind::Turn, i, a, turn - limits_.max_turn_rad});
      }
    }
  }
  report.length_m = polyline_length_m(points);
  if (max_range_m && report.length_m > *max_range_m + length_slack_m) {
    out.push_back({ViolationKind::MaxRange, segments - 1, points.back(),
                   report.length_m - *max_range_m});
  }
  return report;
}

}  // namespace uavplan
