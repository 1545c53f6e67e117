#pragma once
#include <span>
#include <string>
#include <vector>

#include "uavplan/core/vec.hpp"

namespace uavplan {

/// A polyline of waypoints in the local frame, optionally with extra per-point columns
/// (t, yaw, pitch, ...) for time-sampled flown paths. The CSV format (x,y,z first) maps
/// one to one onto this type.
struct Trajectory {
  std::vector<Vec3> points;
  std::vector<std::string> extra_columns;
  /// Row-major: points.size() rows of extra_columns.size() values.
  std::vector<double> extra_values;

  bool empty() const noexcept { return points.empty(); }
  std::size_t size() const noexcept { return points.size(); }
  double extra(std::size_t row, std::size_t column) const { return extra_values[row * extra_columns.size() + column]; }
};

/// Sum of segment lengths, metres.
double polyline_length_m(std::span<const Vec3> points);

}  // namespace uavplan
