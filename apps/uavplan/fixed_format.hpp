#pragma once
// Number formatting shared by the commands that print reports (check, validate).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace uavplan::cli {

inline constexpr double rad_to_deg = 180.0 / std::numbers::pi;

/// From this magnitude on, fixed() writes six significant digits and an exponent: a
/// metre count of 1e9 (a million kilometres) is already no position on a map, and 1e308
/// in fixed notation is 309 digits, which overflowed the buffer and printed cut off.
inline constexpr double fixed_scientific_from = 1e9;

/// v with a fixed number of decimals; beyond fixed_scientific_from and for non-zero
/// magnitudes below 1e-6 (which would print as a bare 0), %.6g: 1e+308, -2.5e-09. NaN and
/// infinities print as nan and inf.
inline std::string fixed(double v, int decimals = 1) {
  char buffer[64];
  const double magnitude = std::abs(v);
  if (magnitude >= fixed_scientific_from || (magnitude > 0.0 && magnitude < 1e-6)) {
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  }
  return buffer;
}

}  // namespace uavplan::cli
