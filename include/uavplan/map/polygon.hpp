#pragma once
#include <span>

#include "uavplan/core/vec.hpp"
#include "uavplan/map/map_bounds.hpp"

namespace uavplan {

/// Even-odd rule; the ring may be open or closed (a repeated first vertex is harmless).
bool point_in_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept;

/// Horizontal bounding box of a ring.
MapBounds polygon_bounds(std::span<const Vec2> ring) noexcept;

}  // namespace uavplan
