#include "uavplan/map/analytic_terrain.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

AnalyticTerrain::AnalyticTerrain(std::optional<BaseTerrain> base, std::vector<Peak> peaks,
                                 double horizontal_unit_m)
    : base_(std::move(base)), peaks_(std::move(peaks)), unit_m_(horizontal_unit_m) {}

double AnalyticTerrain::base_height_m(double x_m, double y_m) const {
  if (!base_) return 0.0;
  const BaseTerrain& t = *base_;
  const double x = x_m / unit_m_;
  const double y = y_m / unit_m_;
  const double r = std::sqrt(x * x + y * y);
  const double z1 = std::sin(y + t.a) + t.b * std::sin(x) + t.c * std::cos(t.d * r) +
                    t.e * std::cos(y) + t.f * std::sin(t.g * r);
  return t.scale_m * (z1 + t.offset);
}

double AnalyticTerrain::peaks_height_m(double x_m, double y_m) const {
  double z2 = 0.0;
  for (const Peak& p : peaks_) {
    const double u = (x_m - p.x_m) / p.x_decay_m;
    const double v = (y_m - p.y_m) / p.y_decay_m;
    z2 += p.height_m * std::exp(-u * u - v * v);
  }
  return z2;
}

double AnalyticTerrain::height_m(double x_m, double y_m) const {
  return std::max(base_height_m(x_m, y_m), peaks_height_m(x_m, y_m));
}

}  // namespace uavplan
