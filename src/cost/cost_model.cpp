#include "uavplan/cost/cost_model.hpp"

#include <algorithm>
#include <cmath>

namespace uavplan {

CostModel::CostModel(const MapQuery& map, CostWeights weights)
    : map_(map), weights_(weights), step_m_(map.resolution_m() * 0.5) {}

double CostModel::segment_exposure_m(const Vec3& a, const Vec3& b) const {
  const double len = (b - a).norm();
  if (len <= 0.0) return 0.0;
  // Capped like the validator's sampling: an absurd segment must not overflow the count.
  const auto n = static_cast<std::size_t>(std::min(std::ceil(len / step_m_), 1.0e6));
  const double h = len / double(n);
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = (double(k) + 0.5) / double(n);
    sum += map_.threat_probability(a + t * (b - a));
  }
  return sum * h;
}

double CostModel::segment_cost(const Vec3& a, const Vec3& b) const {
  const double exposure = weights_.exposure != 0.0 ? segment_exposure_m(a, b) : 0.0;
  return weights_.length * (b - a).norm() + weights_.exposure * exposure;
}

CostBreakdown CostModel::evaluate(std::span<const Vec3> points) const {
  CostBreakdown c;
  for (std::size_t i = 1; i < points.size(); ++i) {
    c.length_m += (points[i] - points[i - 1]).norm();
    c.exposure_m += segment_exposure_m(points[i - 1], points[i]);
  }
  c.total = weights_.length * c.length_m + weights_.exposure * c.exposure_m;
  return c;
}

}  // namespace uavplan
