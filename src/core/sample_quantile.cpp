#include "uavplan/core/sample_quantile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace uavplan {

namespace {

std::vector<double> sorted(std::span<const double> values) {
  std::vector<double> s(values.begin(), values.end());
  std::sort(s.begin(), s.end());
  return s;
}

}  // namespace

double interpolated_quantile(std::span<const double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> s = sorted(values);
  const double at = std::clamp(q, 0.0, 1.0) * double(s.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (at - double(lo)) * (s[hi] - s[lo]);
}

double nearest_rank_quantile(std::span<const double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> s = sorted(values);
  const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * double(s.size())));
  return s[std::min(s.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace uavplan
