#pragma once
// Number formatting shared by the commands that print reports (check, validate).
#include <cstdio>
#include <numbers>
#include <string>

namespace uavplan::cli {

inline constexpr double rad_to_deg = 180.0 / std::numbers::pi;

/// v with a fixed number of decimals.
inline std::string fixed(double v, int decimals = 1) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace uavplan::cli
