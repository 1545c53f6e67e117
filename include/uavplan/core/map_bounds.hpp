#pragma once

namespace uavplan {

/// Axis-aligned horizontal extent of a flight area, metres in the local frame.
struct MapBounds {
  double x_min_m = 0.0;
  double x_max_m = 0.0;
  double y_min_m = 0.0;
  double y_max_m = 0.0;

  friend bool operator==(const MapBounds&, const MapBounds&) = default;

  bool contains(double x, double y) const noexcept {
    return x >= x_min_m && x <= x_max_m && y >= y_min_m && y <= y_max_m;
  }
  double width_m() const noexcept { return x_max_m - x_min_m; }
  double depth_m() const noexcept { return y_max_m - y_min_m; }
  /// The box grown by m metres on every side.
  MapBounds grown(double m) const noexcept { return {x_min_m - m, x_max_m + m, y_min_m - m, y_max_m + m}; }
  /// Whether the two closed boxes share a point.
  bool overlaps(const MapBounds& o) const noexcept {
    return x_min_m <= o.x_max_m && o.x_min_m <= x_max_m && y_min_m <= o.y_max_m && o.y_min_m <= y_max_m;
  }
};

}  // namespace uavplan
