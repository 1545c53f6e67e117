#pragma once
#include <cstddef>
#include <optional>
#include <span>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

/// Even-odd rule; the ring may be open or closed (a repeated first vertex is harmless).
bool point_in_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept;

/// Horizontal bounding box of a ring.
MapBounds polygon_bounds(std::span<const Vec2> ring) noexcept;

/// Where a ring meets itself. Edge i runs from vertex i to vertex i + 1, the last edge back
/// to vertex 0; a closing vertex equal to vertex 0 is not an edge of its own, so the
/// numbers are the same whether the ring is written open or closed.
struct RingCrossing {
  std::size_t first_edge = 0;
  std::size_t second_edge = 0;  ///< > first_edge
  Vec2 point = Vec2::Zero();    ///< a point on both edges: where they cross, touch or overlap
};

/// The self-crossing of the ring with the lowest first edge (then second edge), or nullopt
/// when the ring is simple. Edges that cross, touch or overlap along a line all count, and
/// so does a vertex repeated anywhere but as the closing copy of vertex 0 (a ring listed
/// twice, a keyhole's seam, a vertex written twice in a row): the even-odd rule of
/// point_in_polygon reads the inside of such rings as outside, so the one rule for every
/// source of zones and footprints is that their rings have none. Neighbouring edges meet
/// only at their shared vertex unless one folds back along the other. Any units: the test
/// is on the coordinates as given. Edges are swept by their lowest x and compared only
/// when their boxes overlap, so a real ring compares each edge with its few neighbours;
/// rings whose edges' boxes all overlap are the quadratic worst case.
std::optional<RingCrossing> first_self_crossing(std::span<const Vec2> ring);

/// All vertices on one line, to rounding relative to the ring's size: the ring encloses
/// nothing. Tested on its own rather than by the signed area, which is also zero for a
/// symmetric bow-tie.
bool ring_is_collinear(std::span<const Vec2> ring) noexcept;

}  // namespace uavplan
