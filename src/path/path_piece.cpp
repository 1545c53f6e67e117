#include "uavplan/path/path_piece.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uavplan {

namespace {

/// Integral of sqrt(h^2 + v^2) dv, the 3D length element of a piece (closed form).
double length_antiderivative(double h, double v) noexcept {
  const double r = std::hypot(h, v);
  return 0.5 * (v * r + h * h * std::asinh(v / h));
}

/// Is angle `a` on the arc that starts at `start` and sweeps `sweep` (signed)?
bool angle_on_arc(double a, double start, double sweep) noexcept {
  const double two_pi = 2.0 * std::numbers::pi;
  double rel = std::fmod(a - start, two_pi);
  if (sweep >= 0.0) {
    if (rel < 0.0) rel += two_pi;
    return rel <= sweep;
  }
  if (rel > 0.0) rel -= two_pi;
  return rel >= sweep;
}

}  // namespace

void AltitudeProfile::range(double u0, double u1, double& z_min, double& z_max) const noexcept {
  const double a = at(u0);
  const double b = at(u1);
  z_min = std::min(a, b);
  z_max = std::max(a, b);
  if (c2 != 0.0) {
    const double vertex = -c1 / (2.0 * c2);
    if (vertex > u0 && vertex < u1) {
      const double v = at(vertex);
      z_min = std::min(z_min, v);
      z_max = std::max(z_max, v);
    }
  }
}

Vec2 PathPiece::horizontal_at(double u) const noexcept {
  if (shape == Shape::Line) return from + u * (to - from);
  const double a = start_angle_rad + u * sweep_rad;
  return centre + radius_m * Vec2(std::cos(a), std::sin(a));
}

double PathPiece::heading_at(double u) const noexcept {
  if (shape == Shape::Line) {
    const Vec2 d = to - from;
    return std::atan2(d.y(), d.x());
  }
  const double a = start_angle_rad + u * sweep_rad;
  // Counter-clockwise travel heads 90 degrees left of the radius, clockwise 90 right.
  return a + (sweep_rad >= 0.0 ? 0.5 : -0.5) * std::numbers::pi;
}

double PathPiece::curvature() const noexcept {
  if (shape == Shape::Line || !(radius_m > 0.0)) return 0.0;
  return (sweep_rad >= 0.0 ? 1.0 : -1.0) / radius_m;
}

double PathPiece::grade_at(double u) const noexcept {
  const double dz = z.slope(u);
  if (horizontal_length_m > 0.0) return dz / horizontal_length_m;
  if (dz == 0.0) return 0.0;
  return dz > 0.0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
}

double PathPiece::length_m() const noexcept {
  const double h = horizontal_length_m;
  const double v0 = z.c1;
  const double v1 = z.c1 + 2.0 * z.c2;
  if (std::abs(z.c2) < 1e-12) return std::hypot(h, z.c1);
  if (h < 1e-12) {
    // Vertical piece: the length is the integral of |dz/du|.
    if (v0 * v1 >= 0.0) return std::abs(z.at(1.0) - z.at(0.0));
    const double turn = -z.c1 / (2.0 * z.c2);
    return std::abs(z.at(turn) - z.at(0.0)) + std::abs(z.at(1.0) - z.at(turn));
  }
  return (length_antiderivative(h, v1) - length_antiderivative(h, v0)) / (2.0 * z.c2);
}

MapBounds PathPiece::horizontal_bounds() const noexcept {
  const Vec2 a = horizontal_at(0.0);
  const Vec2 b = horizontal_at(1.0);
  MapBounds box{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())};
  if (shape == Shape::Arc) {
    // The circle's extreme points that the arc passes through.
    const double half_pi = 0.5 * std::numbers::pi;
    for (int k = 0; k < 4; ++k) {
      const double ang = k * half_pi;
      if (!angle_on_arc(ang, start_angle_rad, sweep_rad)) continue;
      const Vec2 p = centre + radius_m * Vec2(std::cos(ang), std::sin(ang));
      box.x_min_m = std::min(box.x_min_m, p.x());
      box.x_max_m = std::max(box.x_max_m, p.x());
      box.y_min_m = std::min(box.y_min_m, p.y());
      box.y_max_m = std::max(box.y_max_m, p.y());
    }
  }
  return box;
}

double PathPiece::arc_parameter(double angle_rad) const noexcept {
  const double two_pi = 2.0 * std::numbers::pi;
  double rel = std::fmod(angle_rad - start_angle_rad, two_pi);
  if (sweep_rad >= 0.0) {
    if (rel < 0.0) rel += two_pi;
  } else if (rel > 0.0) {
    rel -= two_pi;
  }
  if (sweep_rad == 0.0) return -1.0;
  const double u = rel / sweep_rad;
  return u > 0.0 && u < 1.0 ? u : -1.0;
}

PathPiece PathPiece::sub_piece(double u0, double u1) const noexcept {
  PathPiece p = *this;
  const double du = u1 - u0;
  if (shape == Shape::Line) {
    p.from = horizontal_at(u0);
    p.to = horizontal_at(u1);
  } else {
    p.start_angle_rad = start_angle_rad + u0 * sweep_rad;
    p.sweep_rad = du * sweep_rad;
  }
  // z(u0 + du w) as a polynomial in w.
  p.z.c0 = z.at(u0);
  p.z.c1 = du * z.slope(u0);
  p.z.c2 = du * du * z.c2;
  p.horizontal_length_m = du * horizontal_length_m;
  return p;
}

PathPiece PathPiece::line(const Vec3& a, const Vec3& b, std::size_t leg) noexcept {
  PathPiece p;
  p.shape = Shape::Line;
  p.from = horizontal(a);
  p.to = horizontal(b);
  p.z = {a.z(), b.z() - a.z(), 0.0};
  p.horizontal_length_m = std::hypot(p.to.x() - p.from.x(), p.to.y() - p.from.y());
  p.leg = leg;
  return p;
}

}  // namespace uavplan
