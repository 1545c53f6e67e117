#include "uavplan/map/threat.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

double Threat::height_m(double x_m_, double y_m_, double unit_m) const noexcept {
  return alpha / power(denominator(x_m_, y_m_, unit_m), n);
}

Vec2 Threat::support_half_extent_m(double cutoff_m, double unit_m) const noexcept {
  // alpha / D^n >= cutoff  <=>  D <= (alpha / cutoff)^(1/n); solve each axis alone.
  const double d_max = std::pow(alpha / cutoff_m, 1.0 / n);
  const double excess = std::max(0.0, d_max - b);
  return {std::sqrt(excess / c) * unit_m, std::sqrt(excess / d) * unit_m};
}

Vec2 Threat::influence_half_axes_m(double min_probability, double unit_m) const noexcept {
  // p = (b / (b + c dx^2 + d dy^2))^n >= P  <=>  c dx^2 + d dy^2 <= b (P^(-1/n) - 1).
  const double p = std::clamp(min_probability, 1e-9, 1.0);
  const double reach = std::max(0.0, b * (std::pow(p, -1.0 / n) - 1.0));
  return {std::sqrt(reach / std::max(c, 1e-12)) * unit_m, std::sqrt(reach / std::max(d, 1e-12)) * unit_m};
}

}  // namespace uavplan
