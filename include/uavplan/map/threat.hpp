#pragma once
#include <string>

#include "uavplan/core/vec.hpp"

namespace uavplan {

/// A smooth threat of eq. 10: f(x, y) = alpha / (b + c dx^2 + d dy^2)^n, with dx, dy in
/// formula units (metres / horizontal_unit_m) and f in metres. f enters the fused height
/// (threat avoidance becomes terrain avoidance). Its probability is the field normalised
/// by its peak, p = f / f(centre) = (b / (b + c dx^2 + d dy^2))^n in (0, 1], independent
/// of altitude (docs/architecture.md explains the choice).
struct Threat {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  double alpha = 0.0;
  double b = 1.0;
  double c = 1.0;
  double d = 1.0;
  double n = 1.0;

  friend bool operator==(const Threat&, const Threat&) = default;

  /// Height of the threat field at a point, metres (eq. 10).
  double height_m(double x_m_, double y_m_, double horizontal_unit_m) const noexcept;
  /// Threat probability at a point, in [0, 1].
  double probability(double x_m_, double y_m_, double horizontal_unit_m) const noexcept;
  /// Half-widths (metres) of the box outside which f < cutoff_m; used to bound the grid
  /// cells touched when a threat is fused at run time.
  Vec2 support_half_extent_m(double cutoff_m, double horizontal_unit_m) const noexcept;
};

}  // namespace uavplan
