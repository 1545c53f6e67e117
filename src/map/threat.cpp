#include "uavplan/map/threat.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

namespace {
double denominator(const Threat& t, double x_m, double y_m, double unit_m) noexcept {
  const double dx = (x_m - t.x_m) / unit_m;
  const double dy = (y_m - t.y_m) / unit_m;
  return t.b + t.c * dx * dx + t.d * dy * dy;
}
// pow(x, 1) is x exactly, and n = 1 is the common case (the paper's threats), where the
// call was a tenth of the map's build.
double power(double x, double n) noexcept { return n == 1.0 ? x : std::pow(x, n); }
}  // namespace

double Threat::height_m(double x_m_, double y_m_, double unit_m) const noexcept {
  return alpha / power(denominator(*this, x_m_, y_m_, unit_m), n);
}

double Threat::probability(double x_m_, double y_m_, double unit_m) const noexcept {
  return power(b / denominator(*this, x_m_, y_m_, unit_m), n);
}

Vec2 Threat::support_half_extent_m(double cutoff_m, double unit_m) const noexcept {
  // alpha / D^n >= cutoff  <=>  D <= (alpha / cutoff)^(1/n); solve each axis alone.
  const double d_max = std::pow(alpha / cutoff_m, 1.0 / n);
  const double excess = std::max(0.0, d_max - b);
  return {std::sqrt(excess / c) * unit_m, std::sqrt(excess / d) * unit_m};
}

}  // namespace uavplan
