#pragma once
#include <cmath>
#include <string>

#include "uavplan/core/vec.hpp"

namespace uavplan {

/// A smooth threat of eq. 10: f(x, y) = alpha / (b + c dx^2 + d dy^2)^n, with dx, dy in
/// formula units (metres / horizontal_unit_m) and f in metres. f enters the fused height
/// (threat avoidance becomes terrain avoidance). Its probability is the field normalised
/// by its peak, p = f / f(centre) = (b / (b + c dx^2 + d dy^2))^n in (0, 1], independent
/// of altitude (docs/architecture.md explains the choice).
struct Threat {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double alpha = 0.0;
  double b = 1.0;
  double c = 1.0;
  double d = 1.0;
  double n = 1.0;

  friend bool operator==(const Threat&, const Threat&) = default;

  /// Height of the threat field at a point, metres (eq. 10).
  double height_m(double x_m_, double y_m_, double horizontal_unit_m) const noexcept;
  /// Threat probability at a point, in [0, 1]. Inline: it is evaluated at every quadrature
  /// sample of every cost integral.
  double probability(double x_m_, double y_m_, double horizontal_unit_m) const noexcept {
    return power(b / denominator(x_m_, y_m_, horizontal_unit_m), n);
  }
  /// Half-widths (metres) of the box outside which f < cutoff_m; used to bound the grid
  /// cells touched when a threat is fused at run time.
  Vec2 support_half_extent_m(double cutoff_m, double horizontal_unit_m) const noexcept;
  /// Half-axes (metres) of the ellipse inside which the probability is at least
  /// min_probability (in (0, 1]): the threat's region of influence.
  Vec2 influence_half_axes_m(double min_probability, double horizontal_unit_m) const noexcept;

 private:
  double denominator(double x_m_, double y_m_, double unit_m) const noexcept {
    const double dx = (x_m_ - x_m) / unit_m;
    const double dy = (y_m_ - y_m) / unit_m;
    return b + c * dx * dx + d * dy * dy;
  }
  /// pow(v, 1) is v exactly (IEEE 754), so the common n = 1 skips the call and gives the
  /// same bits; the height is evaluated at every node the threat reaches when the map is
  /// built.
  static double power(double v, double exponent) noexcept { return exponent == 1.0 ? v : std::pow(v, exponent); }
};

}  // namespace uavplan
