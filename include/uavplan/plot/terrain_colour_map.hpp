#pragma once
#include "uavplan/plot/rgb_colour.hpp"

namespace uavplan::plot {

/// Hypsometric tints for ground heights: lowland green through ochre and brown to
/// near-white summits, stretched over [low_m, high_m] (heights outside clamp).
class TerrainColourMap {
 public:
  TerrainColourMap(double low_m, double high_m) noexcept;

  RgbColour at(double height_m) const noexcept;
  double low_m() const noexcept { return low_m_; }
  double high_m() const noexcept { return high_m_; }

 private:
  double low_m_;
  double high_m_;
};

}  // namespace uavplan::plot
