#include "uavplan/path/flyable_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "uavplan/core/input_error.hpp"

namespace uavplan {

namespace {

// Below this a leg has no horizontal direction (a vertical leg).
constexpr double min_horizontal_m = 1e-9;
// tan(theta / 2) stays finite: a reversal gets a huge but finite tangent, which no leg
// holds, so the fit check reports it.
constexpr double max_fillet_turn_rad = std::numbers::pi - 1e-6;

double cross2(const Vec2& a, const Vec2& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }
Vec2 left_normal(const Vec2& d) noexcept { return {-d.y(), d.x()}; }

struct Leg {
  Vec2 start = Vec2::Zero();
  Vec2 dir = Vec2::Zero();
  double length_m = 0.0;  ///< horizontal
  double grade = 0.0;     ///< dz / horizontal distance (0 for a vertical leg)
  bool vertical = false;
};

struct Corner {
  double turn_rad = 0.0;
  double tangent_m = 0.0;
  double transition_m = 0.0;
  double radius_m = 0.0;  ///< after shrinking to fit
  Vec2 centre = Vec2::Zero();
  double start_angle_rad = 0.0;
};

/// tan_half = tan(abs_turn / 2), which the caller has already.
double speed_factor(double abs_turn, double tan_half) noexcept {
  // Horizontal arc length 2T in sigma is flown as R theta: the arc is slower in sigma by
  // tan(theta/2) / (theta/2) >= 1, so its grades and pitch curvature are that much steeper.
  return abs_turn > 1e-9 ? tan_half / (0.5 * abs_turn) : 1.0;
}

/// The path's description leg by leg in sigma, from which pieces are cut.
class PathLayout {
 public:
  /// sigma: room for w.size() values (filled here).
  PathLayout(std::span<const Vec3> w, std::span<const Leg> legs, std::span<const Corner> corners,
             std::span<double> sigma)
      : w_(w), legs_(legs), c_(corners), sigma_(sigma) {
    sigma_[0] = 0.0;
    for (std::size_t k = 0; k < legs_.size(); ++k) sigma_[k + 1] = sigma_[k] + legs_[k].length_m;
  }

  /// Calls out(piece) for every piece, leg by leg.
  template <class Out>
  void cut(Out&& out) const {
    for (std::size_t k = 0; k < legs_.size(); ++k) cut_leg(k, out);
  }

 private:
  double altitude(std::size_t k, double sig) const noexcept {
    const double local = sig - sigma_[k];
    const double to_end = sigma_[k + 1] - sig;
    if (k >= 1 && local < c_[k].transition_m) return blend(k, sig);
    if (k + 1 < c_.size() - 1 && to_end < c_[k + 1].transition_m) return blend(k + 1, sig);
    return w_[k].z() + legs_[k].grade * local;
  }
  double blend(std::size_t i, double sig) const noexcept {
    const double wi = c_[i].transition_m;
    const double g_in = legs_[i - 1].grade;
    const double g_out = legs_[i].grade;
    const double d = sig - sigma_[i];
    return w_[i].z() + g_in * d + (g_out - g_in) * (d + wi) * (d + wi) / (4.0 * wi);
  }
  /// Fillet angle at waypoint i for sigma in [sigma_i - T, sigma_i + T].
  double arc_angle(std::size_t i, double sig) const noexcept {
    const double t = (sig - sigma_[i] + c_[i].tangent_m) / (2.0 * c_[i].tangent_m);
    return c_[i].start_angle_rad + t * c_[i].turn_rad;
  }

  template <class Out>
  void cut_leg(std::size_t k, Out& out) const {
    const Leg& leg = legs_[k];
    const double s0 = sigma_[k];
    const double s1 = sigma_[k + 1];
    if (leg.vertical) {
      out(PathPiece::line(w_[k], w_[k + 1], k));
      return;
    }
    const bool has_start_corner = k >= 1;
    const bool has_end_corner = k + 1 < c_.size() - 1;
    const double t_start = has_start_corner ? c_[k].tangent_m : 0.0;
    const double t_end = has_end_corner ? c_[k + 1].tangent_m : 0.0;
    std::array<double, 6> cuts{s0,
                               s0 + t_start,
                               s1 - t_end,
                               s1,
                               s0 + (has_start_corner ? c_[k].transition_m : 0.0),
                               s1 - (has_end_corner ? c_[k + 1].transition_m : 0.0)};
    for (double& v : cuts) v = std::clamp(v, s0, s1);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
      const double a = cuts[j];
      const double b = cuts[j + 1];
      if (b - a <= 1e-9 * std::max(1.0, s1)) continue;
      const double mid = 0.5 * (a + b);
      PathPiece p;
      p.leg = k;
      if (has_start_corner && t_start > 0.0 && mid - s0 < t_start) {
        arc_piece(k, a, b, p);
      } else if (has_end_corner && t_end > 0.0 && s1 - mid < t_end) {
        arc_piece(k + 1, a, b, p);
      } else {
        p.shape = PathPiece::Shape::Line;
        p.from = leg.start + (a - s0) * leg.dir;
        p.to = leg.start + (b - s0) * leg.dir;
        p.horizontal_length_m = b - a;
      }
      // The altitude is quadratic in sigma on [a, b] and sigma is linear in u: three
      // values give the polynomial exactly.
      const double za = altitude(k, a);
      const double zm = altitude(k, mid);
      const double zb = altitude(k, b);
      p.z.c0 = za;
      p.z.c2 = 2.0 * (za - 2.0 * zm + zb);
      p.z.c1 = zb - za - p.z.c2;
      out(p);
    }
  }

  void arc_piece(std::size_t i, double a, double b, PathPiece& p) const {
    const Corner& c = c_[i];
    p.shape = PathPiece::Shape::Arc;
    p.centre = c.centre;
    p.radius_m = c.radius_m;
    p.start_angle_rad = arc_angle(i, a);
    p.sweep_rad = arc_angle(i, b) - p.start_angle_rad;
    p.horizontal_length_m = c.radius_m * std::abs(p.sweep_rad);
  }

  std::span<const Vec3> w_;
  std::span<const Leg> legs_;
  std::span<const Corner> c_;
  std::span<double> sigma_;
};

void make_legs(std::span<const Vec3> w, std::span<Leg> legs) noexcept {
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    Leg& leg = legs[k];
    leg.start = horizontal(w[k]);
    const Vec2 d = horizontal(w[k + 1]) - leg.start;
    leg.length_m = std::hypot(d.x(), d.y());
    leg.vertical = leg.length_m < min_horizontal_m;
    leg.dir = leg.vertical ? Vec2::Zero() : Vec2(d / leg.length_m);
    leg.grade = leg.vertical ? 0.0 : (w[k + 1].z() - w[k].z()) / leg.length_m;
  }
}

/// Shrinks the extents that do not fit their legs (recording the shortfalls, if asked)
/// and places every fillet.
void fit_corners(std::span<const Vec3> w, std::span<const Leg> legs, std::span<Corner> corners,
                 std::span<double> turn_shortfall, std::span<double> pitch_shortfall) noexcept {
  const std::size_t n = w.size();
  auto scale = [&](std::size_t k, bool turn) {
    if (k >= legs.size()) return 1.0;
    const double L = legs[k].length_m;
    const double need =
        turn ? corners[k].tangent_m + corners[k + 1].tangent_m : corners[k].transition_m + corners[k + 1].transition_m;
    return need > L && need > 0.0 ? L / need : 1.0;
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double L = legs[k].length_m;
    if (!turn_shortfall.empty()) {
      turn_shortfall[k] = std::max(0.0, corners[k].tangent_m + corners[k + 1].tangent_m - L);
      pitch_shortfall[k] = std::max(0.0, corners[k].transition_m + corners[k + 1].transition_m - L);
    }
  }
  // A corner shrinks by the tighter of its two legs' scales, each read from the extents
  // before anything shrank: leg i's is taken before corner i changes.
  double before_turn = scale(0, true), before_pitch = scale(0, false);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double after_turn = scale(i, true), after_pitch = scale(i, false);
    corners[i].tangent_m *= std::min(before_turn, after_turn);
    corners[i].transition_m *= std::min(before_pitch, after_pitch);
    before_turn = after_turn;
    before_pitch = after_pitch;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    Corner& c = corners[i];
    const double abs_turn = std::min(std::abs(c.turn_rad), max_fillet_turn_rad);
    if (c.tangent_m <= 0.0 || abs_turn <= 1e-12) {
      c.tangent_m = 0.0;
      continue;
    }
    c.radius_m = c.tangent_m / std::tan(0.5 * abs_turn);
    const Vec2& d_in = legs[i - 1].dir;
    const Vec2 t1 = horizontal(w[i]) - c.tangent_m * d_in;
    const double side = c.turn_rad > 0.0 ? 1.0 : -1.0;
    c.centre = t1 + side * c.radius_m * left_normal(d_in);
    const Vec2 r = t1 - c.centre;
    c.start_angle_rad = std::atan2(r.y(), r.x());
    c.turn_rad = side * abs_turn;
  }
}

void finish_lengths(FlyablePath& path) {
  path.piece_start_m.assign(path.pieces.size() + 1, 0.0);
  for (std::size_t k = 0; k < path.pieces.size(); ++k) {
    path.piece_start_m[k + 1] = path.piece_start_m[k] + path.pieces[k].length_m();
  }
}

}  // namespace

CornerExtent corner_extent(const Vec3& a, const Vec3& b, const Vec3& c, const TurnRadii& radii) noexcept {
  CornerExtent e;
  const Vec2 u = horizontal(b) - horizontal(a);
  const Vec2 v = horizontal(c) - horizontal(b);
  const double lu = u.norm();
  const double lv = v.norm();
  if (lu < min_horizontal_m || lv < min_horizontal_m) return e;
  e.turn_rad = std::atan2(cross2(u, v), u.dot(v));
  const double abs_turn = std::min(std::abs(e.turn_rad), max_fillet_turn_rad);
  // One tan for the tangent and the speed factor (the search's corner check and DE's
  // fitness call this for every candidate corner).
  e.tan_half_turn = std::tan(0.5 * abs_turn);
  e.tangent_m = radii.horizontal_m * e.tan_half_turn;
  const double g_in = (b.z() - a.z()) / lu;
  const double g_out = (c.z() - b.z()) / lv;
  e.speed_factor = speed_factor(abs_turn, e.tan_half_turn);
  const double f = e.speed_factor;
  e.transition_m = 0.5 * radii.vertical_m * std::abs(g_out - g_in) * f * f;
  return e;
}

FlyablePath make_flyable_path(std::span<const Vec3> w, const TurnRadii& radii) {
  FlyablePath path;
  path.waypoints.assign(w.begin(), w.end());
  const std::size_t n = w.size();
  path.tangent_m.assign(n, 0.0);
  path.transition_m.assign(n, 0.0);
  if (n < 2) return path;

  std::vector<Leg> legs(n - 1);
  make_legs(w, legs);
  std::vector<Corner> corners(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const CornerExtent e = corner_extent(w[i - 1], w[i], w[i + 1], radii);
    corners[i].turn_rad = e.turn_rad;
    corners[i].tangent_m = e.tangent_m;
    corners[i].transition_m = e.transition_m;
    path.tangent_m[i] = e.tangent_m;
    path.transition_m[i] = e.transition_m;
  }
  path.turn_shortfall_m.assign(n - 1, 0.0);
  path.pitch_shortfall_m.assign(n - 1, 0.0);
  fit_corners(w, legs, corners, path.turn_shortfall_m, path.pitch_shortfall_m);
  std::vector<double> sigma(n);
  const PathLayout layout(w, legs, corners, sigma);
  layout.cut([&](const PathPiece& p) { path.pieces.push_back(p); });
  finish_lengths(path);
  return path;
}

std::size_t corner_pieces(const Vec3& a, const Vec3& b, const Vec3& c, const TurnRadii& radii,
                          std::span<PathPiece, max_corner_pieces> out) noexcept {
  const std::array<Vec3, 3> w{a, b, c};
  std::array<Leg, 2> legs;
  make_legs(w, legs);
  std::array<Corner, 3> corners{};
  const CornerExtent e = corner_extent(a, b, c, radii);
  corners[1].turn_rad = e.turn_rad;
  corners[1].tangent_m = e.tangent_m;
  corners[1].transition_m = e.transition_m;
  fit_corners(w, legs, corners, {}, {});
  std::array<double, 3> sigma{};
  const PathLayout layout(w, legs, corners, sigma);
  std::size_t count = 0;
  layout.cut([&](const PathPiece& p) {
    if (count < out.size()) out[count++] = p;
  });
  return count;
}

FlyablePath make_polyline_path(std::span<const Vec3> points) {
  FlyablePath path;
  path.waypoints.assign(points.begin(), points.end());
  path.tangent_m.assign(points.size(), 0.0);
  path.transition_m.assign(points.size(), 0.0);
  if (points.size() >= 2) {
    path.turn_shortfall_m.assign(points.size() - 1, 0.0);
    path.pitch_shortfall_m.assign(points.size() - 1, 0.0);
  }
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    path.pieces.push_back(PathPiece::line(points[k], points[k + 1], k));
  }
  finish_lengths(path);
  return path;
}

Vec3 FlyablePath::at_length(double s_m) const noexcept {
  if (pieces.empty()) return waypoints.empty() ? Vec3::Zero() : waypoints.front();
  const double s = std::clamp(s_m, 0.0, length_m());
  const auto it = std::upper_bound(piece_start_m.begin(), piece_start_m.end() - 1, s);
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - piece_start_m.begin() - 1, 0)), pieces.size() - 1);
  const double len = piece_start_m[k + 1] - piece_start_m[k];
  const double u = len > 0.0 ? std::clamp((s - piece_start_m[k]) / len, 0.0, 1.0) : 0.0;
  return pieces[k].at(u);
}

std::vector<Vec3> FlyablePath::densify(double max_step_m) const {
  std::vector<Vec3> out;
  if (pieces.empty()) return waypoints;
  const double step = max_step_m > 0.0 ? max_step_m : std::numeric_limits<double>::infinity();
  // Equal steps in u are at most this long in 3D: the speed |dP/du| is largest at an end
  // (the altitude's slope is linear in u), so no chord exceeds the step.
  const auto steps_of = [step](const PathPiece& p) {
    const double fastest =
        std::hypot(p.horizontal_length_m, std::max(std::abs(p.z.slope(0.0)), std::abs(p.z.slope(1.0))));
    return static_cast<std::size_t>(std::clamp(std::ceil(fastest / step), 1.0, 1e6));
  };
  // The count is the waypoints' doing (a file's coordinates): bounded before allocating.
  double total = 1.0;
  for (const PathPiece& p : pieces) total += double(steps_of(p));
  if (!(total <= max_densified_points)) {
    char why[160];
    std::snprintf(why, sizeof why, "densified every %.3g m the path would have %.3g points, more than %.3g", max_step_m,
                  total, max_densified_points);
    throw InputError("", "waypoints", why);
  }
  out.reserve(static_cast<std::size_t>(total));
  for (const PathPiece& p : pieces) {
    const std::size_t count = steps_of(p);
    for (std::size_t j = 0; j < count; ++j) out.push_back(p.at(double(j) / double(count)));
  }
  out.push_back(pieces.back().at(1.0));
  return out;
}

}  // namespace uavplan
