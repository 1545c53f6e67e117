#pragma once
// Number formatting shared by the commands that print reports (check, validate) or
// write command lines (campaign).
#include <cstdio>
#include <cstdlib>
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

/// v in the fewest significant digits that read back as v (a value for a command line).
inline std::string round_trip(double v) {
  char buffer[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

}  // namespace uavplan::cli
