#pragma once
// Exact horizontal geometry of a path piece against the map's exact shapes (building
// footprints, no-fly polygons and circles), grown by a lateral margin (SPEC §4.1).
#include <array>
#include <cstddef>
#include <span>
#include <utility>

#include "uavplan/core/vec.hpp"
#include "uavplan/path/path_piece.hpp"

namespace uavplan {

/// Stretches [u0, u1] of a piece's parameter, sorted and disjoint. When more than
/// `capacity` would be needed, the last ones are merged: the set only ever grows, so a
/// check built on it stays on the safe side.
struct PieceIntervals {
  static constexpr std::size_t capacity = 16;
  std::array<std::pair<double, double>, capacity> items{};
  std::size_t count = 0;

  bool empty() const noexcept { return count == 0; }
  void clear() noexcept { count = 0; }
  /// Appends [u0, u1] (u0 not before the last stretch's start), merging when it touches.
  void add(double u0, double u1) noexcept;
  const std::pair<double, double>* begin() const noexcept { return items.data(); }
  const std::pair<double, double>* end() const noexcept { return items.data() + count; }
};

/// Horizontal distance from p to the polygon's boundary.
double distance_to_ring(const Vec2& p, std::span<const Vec2> ring) noexcept;
/// Horizontal distance from p to the polygon: 0 inside it.
double distance_to_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept;
/// Horizontal distance from p to the axis-aligned ellipse (filled): 0 inside it. Half-axes
/// may be zero (a segment or a point).
double distance_to_ellipse(const Vec2& p, const Vec2& centre, const Vec2& half_axes) noexcept;

/// Where the piece is inside the polygon or closer than margin_m to it. The parameters
/// where the track crosses the boundary of that grown polygon (its offset edges and the
/// arcs of radius margin_m round its vertices) are solved in closed form, and each
/// stretch between them is classified by its midpoint.
void intervals_near_polygon(const PathPiece& piece, std::span<const Vec2> ring, double margin_m, PieceIntervals& out);
/// Whether the segment pq comes inside the polygon or within margin_m of it anywhere:
/// whether intervals_near_polygon of a line piece from p to q would hold any stretch,
/// without finding where.
bool line_near_polygon(const Vec2& p, const Vec2& q, std::span<const Vec2> ring, double margin_m) noexcept;
/// Where the piece is within radius_m of centre.
void intervals_in_circle(const PathPiece& piece, const Vec2& centre, double radius_m, PieceIntervals& out);

}  // namespace uavplan
