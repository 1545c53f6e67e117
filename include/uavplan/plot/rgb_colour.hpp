#pragma once

namespace uavplan::plot {

/// A colour with components in [0, 1] (cairo's convention), opaque unless alpha says not.
struct RgbColour {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double alpha = 1.0;

  /// Linear blend: t = 0 gives *this, t = 1 gives other.
  constexpr RgbColour mixed_with(const RgbColour& other, double t) const noexcept {
    return {r + (other.r - r) * t, g + (other.g - g) * t, b + (other.b - b) * t, alpha + (other.alpha - alpha) * t};
  }
  /// Each channel multiplied by `light` (Lambert shading), alpha unchanged.
  constexpr RgbColour shaded(double light) const noexcept { return {r * light, g * light, b * light, alpha}; }
  constexpr RgbColour with_alpha(double a) const noexcept { return {r, g, b, a}; }
};

/// The colours every figure shares, so a reader learns them once (the paper's convention:
/// reference red, replanned green).
struct FigurePalette {
  static constexpr RgbColour reference{0.86, 0.08, 0.08};
  static constexpr RgbColour flown{0.05, 0.75, 0.15};
  static constexpr RgbColour static_threat{0.55, 0.22, 0.80};
  /// Anything that appeared in flight (pop-up threat, new no-fly zone).
  static constexpr RgbColour pop_up{1.00, 0.55, 0.00};
  static constexpr RgbColour no_fly_zone{0.15, 0.45, 0.95};
  static constexpr RgbColour building{0.55, 0.56, 0.60};
  static constexpr RgbColour replan_event{0.00, 0.85, 0.95};
  static constexpr RgbColour ceiling{0.10, 0.30, 0.75};
  static constexpr RgbColour ink{0.10, 0.10, 0.12};
};

}  // namespace uavplan::plot
