#include "uavplan/map/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace uavplan {

bool point_in_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

MapBounds polygon_bounds(std::span<const Vec2> ring) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  MapBounds box{inf, -inf, inf, -inf};
  for (const Vec2& v : ring) {
    box.x_min_m = std::min(box.x_min_m, v.x());
    box.x_max_m = std::max(box.x_max_m, v.x());
    box.y_min_m = std::min(box.y_min_m, v.y());
    box.y_max_m = std::max(box.y_max_m, v.y());
  }
  return box;
}

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

int orientation(const Vec2& o, const Vec2& a, const Vec2& b) {
  const double c = cross(o, a, b);
  return (c > 0.0) - (c < 0.0);
}

/// c is known to be collinear with a-b: does it lie within the segment?
bool within(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

/// A point the closed segments p and q share, or nullopt: touching and collinear overlap
/// count as meeting. When an endpoint of one lies on the other, it is that endpoint, so a
/// repeated vertex is reported exactly where it is.
std::optional<Vec2> segments_meet(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const int o1 = orientation(p1, p2, q1);
  const int o2 = orientation(p1, p2, q2);
  const int o3 = orientation(q1, q2, p1);
  const int o4 = orientation(q1, q2, p2);
  if (o1 == 0 && within(p1, p2, q1)) return q1;
  if (o2 == 0 && within(p1, p2, q2)) return q2;
  if (o3 == 0 && within(q1, q2, p1)) return p1;
  if (o4 == 0 && within(q1, q2, p2)) return p2;
  // With no endpoint on the other segment, they meet only by crossing strictly.
  if (o1 * o2 >= 0 || o3 * o4 >= 0) return std::nullopt;
  const Vec2 d = p2 - p1;
  const Vec2 e = q2 - q1;
  const double t = ((q1.x() - p1.x()) * e.y() - (q1.y() - p1.y()) * e.x()) / (d.x() * e.y() - d.y() * e.x());
  return Vec2(p1 + std::clamp(t, 0.0, 1.0) * d);
}

/// Neighbouring edges a-v and v-b share v; they meet elsewhere only when the second folds
/// back along the first (a spike). Then the nearer far end lies on both.
std::optional<Vec2> folds_back(const Vec2& a, const Vec2& v, const Vec2& b) {
  if (orientation(a, v, b) != 0 || !((a - v).dot(b - v) > 0.0)) return std::nullopt;
  return (a - v).squaredNorm() < (b - v).squaredNorm() ? a : b;
}

/// An edge's bounding box; edge i runs from vertex i to vertex i + 1 (mod n).
struct EdgeBox {
  double x_min, x_max, y_min, y_max;
  std::size_t i;
};

std::vector<EdgeBox> edge_boxes(std::span<const Vec2> ring) {
  std::vector<EdgeBox> boxes;
  boxes.reserve(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 &a = ring[i], &b = ring[(i + 1) % ring.size()];
    boxes.push_back(
        {std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y()), i});
  }
  std::sort(boxes.begin(), boxes.end(), [](const EdgeBox& l, const EdgeBox& r) { return l.x_min < r.x_min; });
  return boxes;
}

/// Where edges i < j of the ring meet, beyond the vertex that neighbours share.
std::optional<Vec2> edges_meet(std::span<const Vec2> ring, std::size_t i, std::size_t j) {
  const std::size_t n = ring.size();
  const Vec2 &p1 = ring[i], &p2 = ring[(i + 1) % n], &q1 = ring[j], &q2 = ring[(j + 1) % n];
  if (j == i + 1) return folds_back(p1, p2, q2);            // they share p2 == q1
  if (i == 0 && j == n - 1) return folds_back(q1, p1, p2);  // they share p1 == q2
  return segments_meet(p1, p2, q1, q2);
}

}  // namespace

std::optional<RingCrossing> first_self_crossing(std::span<const Vec2> ring) {
  // The closing copy of vertex 0 is how a ring is written, not a repeated vertex.
  if (ring.size() > 1 && ring.front() == ring.back()) ring = ring.first(ring.size() - 1);
  if (ring.size() < 3) return std::nullopt;  // nothing to cross; the caller counts vertices
  std::optional<std::pair<std::size_t, std::size_t>> first;
  const std::vector<EdgeBox> boxes = edge_boxes(ring);
  for (auto a = boxes.begin(); a != boxes.end(); ++a) {
    for (auto b = a + 1; b != boxes.end() && b->x_min <= a->x_max; ++b) {
      if (b->y_min > a->y_max || b->y_max < a->y_min) continue;
      const std::pair pair{std::min(a->i, b->i), std::max(a->i, b->i)};
      // Every pair is looked at, so the answer does not depend on the order of the sweep.
      if (first && *first < pair) continue;
      if (edges_meet(ring, pair.first, pair.second)) first = pair;
    }
  }
  if (!first) return std::nullopt;
  return RingCrossing{first->first, first->second, *edges_meet(ring, first->first, first->second)};
}

bool ring_is_collinear(std::span<const Vec2> ring) noexcept {
  if (ring.empty()) return true;
  const Vec2& o = ring.front();
  const Vec2& far = *std::max_element(ring.begin(), ring.end(), [&](const Vec2& a, const Vec2& b) {
    return (a - o).squaredNorm() < (b - o).squaredNorm();
  });
  // Relative to the ring's size: rounding leaves collinear vertices slightly off the line.
  const double tolerance = 1e-12 * (far - o).squaredNorm();
  return std::all_of(ring.begin(), ring.end(), [&](const Vec2& p) { return std::abs(cross(o, far, p)) <= tolerance; });
}

}  // namespace uavplan
