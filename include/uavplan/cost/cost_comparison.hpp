#pragma once
// When one J beats another in a comparison of planners or replanners: by more than the
// rounding of the arithmetic that computes J.

namespace uavplan {

/// J is a sum over hundreds of legs and quadrature samples, so the same path reached
/// two ways (a lattice frame's zero offsets decoded back to the local sparse A*'s own
/// waypoints, a polish's last sub-millimetre step) gives a J that differs from the
/// other's by up to about 6e-10 of it, where the smallest real improvement measured over
/// random pop-up events is 1.3e-8 (docs/local-replanning.md, "Wins that were rounding").
inline constexpr double cost_rounding_fraction = 1e-9;

/// j is lower than `than` by more than rounding (false for a NaN on either side; any
/// finite j beats an infinite `than`). Costs are never negative.
constexpr bool cheaper_beyond_rounding(double j, double than) noexcept {
  return j < than * (1.0 - cost_rounding_fraction);
}

}  // namespace uavplan
