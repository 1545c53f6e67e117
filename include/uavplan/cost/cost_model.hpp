#pragma once
#include <cstddef>
#include <span>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_query.hpp"
#include "uavplan/path/flyable_path.hpp"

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

/// Eq. 13, J = sum(w1 L_i + w2 P_i), with P_i the integral of the threat probability p
/// along piece i (3D arc length). The integral is adaptive Simpson to within
/// exposure_tolerance_m per piece (the quadrature's own error estimate; p is smooth). A
/// threat grid's p has a kink at every cell edge, which an estimate from panels wider
/// than a cell can miss: over one, the quadrature starts from panels no wider than its
/// cells (probability_detail_m).
class CostModel {
 public:
  static constexpr double exposure_tolerance_m = 1e-3;

  CostModel(const MapQuery& map, CostWeights weights);

  double segment_exposure_m(const Vec3& a, const Vec3& b) const;
  double piece_exposure_m(const PathPiece& piece) const;
  double segment_cost(const Vec3& a, const Vec3& b) const;
  /// J of the straight polyline through the points (search edges, flown samples).
  CostBreakdown evaluate(std::span<const Vec3> points) const;
  /// J of what is flown: the pieces of a flyable path.
  CostBreakdown evaluate(const FlyablePath& path) const;
  /// Admissible lower bound on the cost from a to b: w1 * |a - b|.
  double lower_bound(const Vec3& a, const Vec3& b) const noexcept { return weights_.length * (b - a).norm(); }

  const CostWeights& weights() const noexcept { return weights_; }
  const MapQuery& map() const noexcept { return map_; }
  /// The finest horizontal detail of the map's threat probability the quadrature resolves
  /// from its first panels, metres: a threat grid's spacing, +inf without one.
  double probability_detail_m() const noexcept { return detail_m_; }

 private:
  /// Equal parts of [0, 1] the quadrature starts from for a piece `horizontal_m` long.
  std::size_t first_parts(double horizontal_m) const noexcept;

  const MapQuery& map_;
  CostWeights weights_;
  double detail_m_;
};

}  // namespace uavplan
