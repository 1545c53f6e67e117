#pragma once
#include <limits>
#include <string>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

/// Airspace that must never be entered: a polygon or a circle footprint with an altitude
/// band [floor_m, ceiling_m] above the datum (default: ground to infinity).
struct NoFlyZone {
  enum class Shape { Polygon, Circle };

  std::string name;
  Shape shape = Shape::Circle;
  std::vector<Vec2> polygon;
  Vec2 centre = Vec2::Zero();
  double radius_m = 0.0;
  double floor_m = -std::numeric_limits<double>::infinity();
  double ceiling_m = std::numeric_limits<double>::infinity();

  friend bool operator==(const NoFlyZone&, const NoFlyZone&) = default;

  bool contains_horizontal(const Vec2& p) const noexcept;
  bool contains(const Vec3& p) const noexcept {
    return p.z() >= floor_m && p.z() <= ceiling_m && contains_horizontal(horizontal(p));
  }
  MapBounds footprint_bounds() const noexcept;
};

}  // namespace uavplan
