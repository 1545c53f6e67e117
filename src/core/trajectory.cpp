#include "uavplan/core/trajectory.hpp"

namespace uavplan {

double polyline_length_m(std::span<const Vec3> points) {
  double total = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) total += (points[i] - points[i - 1]).norm();
  return total;
}

}  // namespace uavplan
