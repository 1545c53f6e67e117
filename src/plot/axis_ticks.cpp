#include "uavplan/plot/axis_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace uavplan::plot {

double nice_tick_step(double low, double high, int target_count) noexcept {
  const double span = std::abs(high - low);
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::vector<double> nice_ticks(double low, double high, int target_count) {
  std::vector<double> ticks;
  if (!std::isfinite(low) || !std::isfinite(high) || !(high > low)) return ticks;
  const double step = nice_tick_step(low, high, target_count);
  const double tolerance = step * 1e-9;
  for (double k = std::ceil((low - tolerance) / step); k * step <= high + tolerance; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < tolerance ? 0.0 : v);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) {
    decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
    // A step like 2.5 needs one more digit than its magnitude says.
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text(buffer);
  if (text == "-0") text = "0";
  return text;
}

}  // namespace uavplan::plot
