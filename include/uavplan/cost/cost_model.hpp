#pragma once
#include <span>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"

namespace uavplan {

/// w1 and w2 of eq. 13.
struct CostWeights {
  double length = 1.0;
  double exposure = 1.0;
};

/// J and its two terms, reported apart.
struct CostBreakdown {
  double length_m = 0.0;
  double exposure_m = 0.0;  ///< integral of threat probability along the path, metres
  double total = 0.0;       ///< J = w1 * length + w2 * exposure
};

/// Eq. 13, J = sum(w1 L_i + w2 P_i), with P_i the integral of p along segment i
/// (midpoint rule at no more than half the map resolution).
class CostModel {
 public:
  CostModel(const MapQuery& map, CostWeights weights);

  double segment_exposure_m(const Vec3& a, const Vec3& b) const;
  double segment_cost(const Vec3& a, const Vec3& b) const;
  CostBreakdown evaluate(std::span<const Vec3> points) const;
  /// Admissible lower bound on the cost from a to b: w1 * |a - b|.
  double lower_bound(const Vec3& a, const Vec3& b) const noexcept {
    return weights_.length * (b - a).norm();
  }

  const CostWeights& weights() const noexcept { return weights_; }
  const MapQuery& map() const noexcept { return map_; }

 private:
  const MapQuery& map_;
  CostWeights weights_;
  double step_m_;
};

}  // namespace uavplan
