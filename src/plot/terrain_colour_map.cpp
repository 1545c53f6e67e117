#include "uavplan/plot/terrain_colour_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace uavplan::plot {

namespace {

struct Stop {
  double t;
  RgbColour colour;
};

// Hypsometric tints as on topographic maps: valleys green, slopes ochre and brown,
// summits pale, so a reader sees the relief without a legend.
constexpr std::array<Stop, 6> stops{{{0.00, {0.20, 0.47, 0.25}},
                                     {0.20, {0.45, 0.65, 0.32}},
                                     {0.40, {0.80, 0.78, 0.45}},
                                     {0.62, {0.70, 0.52, 0.30}},
                                     {0.82, {0.55, 0.42, 0.32}},
                                     {1.00, {0.95, 0.94, 0.92}}}};

}  // namespace

TerrainColourMap::TerrainColourMap(double low_m, double high_m) noexcept
    : low_m_(low_m), high_m_(high_m > low_m ? high_m : low_m + 1.0) {}

RgbColour TerrainColourMap::at(double height_m) const noexcept {
  double t = (height_m - low_m_) / (high_m_ - low_m_);
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  for (std::size_t k = 1; k < stops.size(); ++k) {
    if (t <= stops[k].t) {
      const double u = (t - stops[k - 1].t) / (stops[k].t - stops[k - 1].t);
      return stops[k - 1].colour.mixed_with(stops[k].colour, u);
    }
  }
  return stops.back().colour;
}

}  // namespace uavplan::plot
