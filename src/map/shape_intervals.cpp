#include "uavplan/map/shape_intervals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "uavplan/map/polygon.hpp"

namespace uavplan {

namespace {

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) noexcept {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Candidate crossing parameters, on the stack for small shapes.
class Candidates {
 public:
  void add(double u) {
    if (!(u > 0.0 && u < 1.0)) return;
    if (n_ < small_.size()) {
      small_[n_++] = u;
    } else {
      if (large_.empty()) large_.assign(small_.begin(), small_.end());
      large_.push_back(u);
      ++n_;
    }
  }
  std::span<double> sorted() {
    std::span<double> all =
        large_.empty() ? std::span<double>(small_.data(), n_) : std::span<double>(large_.data(), large_.size());
    std::sort(all.begin(), all.end());
    return all;
  }

 private:
  std::array<double, 96> small_{};
  std::vector<double> large_;
  std::size_t n_ = 0;
};

/// Parameters where the piece meets the line {x : (x - origin) . n = k}.
void cross_line(const PathPiece& p, const Vec2& origin, const Vec2& n, double k, Candidates& out) {
  if (!p.is_arc()) {
    const Vec2 d = p.to - p.from;
    const double dn = d.dot(n);
    if (std::abs(dn) > 1e-15) out.add((k - (p.from - origin).dot(n)) / dn);
    return;
  }
  const double t = (k - (p.centre - origin).dot(n)) / (p.radius_m * n.norm());
  if (std::abs(t) > 1.0) return;
  const double psi = std::atan2(n.y(), n.x());
  const double a = std::acos(t);
  out.add(p.arc_parameter(psi + a));
  out.add(p.arc_parameter(psi - a));
}

/// Parameters where the piece meets the circle of radius r round v.
void cross_circle(const PathPiece& p, const Vec2& v, double r, Candidates& out) {
  if (!p.is_arc()) {
    const Vec2 d = p.to - p.from;
    const Vec2 w = p.from - v;
    const double A = d.squaredNorm();
    if (A < 1e-30) return;
    const double B = 2.0 * w.dot(d);
    const double C = w.squaredNorm() - r * r;
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return;
    const double sq = std::sqrt(disc);
    out.add((-B - sq) / (2.0 * A));
    out.add((-B + sq) / (2.0 * A));
    return;
  }
  const Vec2 cv = p.centre - v;
  const double dist = cv.norm();
  if (dist < 1e-12) return;  // concentric: never crosses (or always on it)
  const double t = (r * r - cv.squaredNorm() - p.radius_m * p.radius_m) / (2.0 * p.radius_m * dist);
  if (std::abs(t) > 1.0) return;
  // (c - v) . e(phi) = |c - v| cos(phi - psi) with psi the direction of (c - v).
  const double psi = std::atan2(cv.y(), cv.x());
  const double a = std::acos(t);
  out.add(p.arc_parameter(psi + a));
  out.add(p.arc_parameter(psi - a));
}

bool boxes_apart(const MapBounds& a, const MapBounds& b, double margin) noexcept {
  return a.x_max_m < b.x_min_m - margin || b.x_max_m + margin < a.x_min_m || a.y_max_m < b.y_min_m - margin ||
         b.y_max_m + margin < a.y_min_m;
}

template <class Inside>
void classify(const PathPiece& piece, Candidates& cand, Inside&& inside, PieceIntervals& out) {
  out.clear();
  std::span<double> cuts = cand.sorted();
  double u0 = 0.0;
  for (std::size_t k = 0; k <= cuts.size(); ++k) {
    const double u1 = k < cuts.size() ? cuts[k] : 1.0;
    if (u1 > u0 || (k == cuts.size() && u0 == 0.0)) {
      if (inside(piece.horizontal_at(0.5 * (u0 + u1)))) out.add(u0, u1);
    }
    u0 = std::max(u0, u1);
  }
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) noexcept {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// Whether segments pq and ab cross properly (each one's ends strictly on either side of
/// the other's line). Touching and collinear cases are not crossings here: an end of one
/// then lies on the other, at distance 0, which the distance tests find.
bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) noexcept {
  const double d1 = cross(a, b, p), d2 = cross(a, b, q), d3 = cross(p, q, a), d4 = cross(p, q, b);
  return ((d1 < 0.0 && d2 > 0.0) || (d1 > 0.0 && d2 < 0.0)) && ((d3 < 0.0 && d4 > 0.0) || (d3 > 0.0 && d4 < 0.0));
}

double squared_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) noexcept {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm();
}

}  // namespace

bool line_near_polygon(const Vec2& p, const Vec2& q, std::span<const Vec2> ring, double margin_m) noexcept {
  if (ring.empty()) return false;
  const MapBounds line{std::min(p.x(), q.x()), std::max(p.x(), q.x()), std::min(p.y(), q.y()), std::max(p.y(), q.y())};
  if (boxes_apart(line, polygon_bounds(ring), margin_m)) return false;
  if (ring.size() >= 3 && point_in_polygon(p, ring)) return true;
  // Outside at p: the segment meets the grown polygon iff it crosses the boundary or
  // comes within the margin of it, and two segments that do not cross are nearest at an
  // end of one of them.
  const double m2 = margin_m * margin_m;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[j];
    const Vec2& b = ring[i];
    if (segments_cross(p, q, a, b)) return true;
    if (squared_segment_distance(p, a, b) <= m2 || squared_segment_distance(q, a, b) <= m2 ||
        squared_segment_distance(a, p, q) <= m2 || squared_segment_distance(b, p, q) <= m2) {
      return true;
    }
  }
  return false;
}

void PieceIntervals::add(double u0, double u1) noexcept {
  if (count > 0 && u0 <= items[count - 1].second + 1e-12) {
    items[count - 1].second = std::max(items[count - 1].second, u1);
    return;
  }
  if (count == capacity) {
    items[count - 1].second = std::max(items[count - 1].second, u1);
    return;
  }
  items[count++] = {u0, u1};
}

double distance_to_ring(const Vec2& p, std::span<const Vec2> ring) noexcept {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) best = std::min(best, segment_distance(p, ring[j], ring[i]));
  return best;
}

double distance_to_ellipse(const Vec2& p, const Vec2& centre, const Vec2& half_axes) noexcept {
  // In the first quadrant (the ellipse is symmetric), the nearest boundary point of an
  // outside point (x, y) is (a^2 x / (t + a^2), b^2 y / (t + b^2)) for the root t > 0 of
  // (a x / (t + a^2))^2 + (b y / (t + b^2))^2 = 1, which decreases in t: bisection.
  const double a = std::abs(half_axes.x()), b = std::abs(half_axes.y());
  const double x = std::abs(p.x() - centre.x()), y = std::abs(p.y() - centre.y());
  if (!(a > 0.0) || !(b > 0.0)) {  // a segment along the other axis, or the centre
    return std::hypot(std::max(0.0, x - a), std::max(0.0, y - b));
  }
  const double u = x / a, v = y / b;
  if (u * u + v * v <= 1.0) return 0.0;
  auto g = [&](double t) {
    const double gx = a * x / (t + a * a), gy = b * y / (t + b * b);
    return gx * gx + gy * gy - 1.0;
  };
  double lo = 0.0, hi = std::max(a, b) * std::hypot(x, y) + std::max(a * a, b * b);
  for (int k = 0; k < 200 && hi - lo > 1e-12 * (1.0 + hi); ++k) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0.0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return std::hypot(x - a * a * x / (t + a * a), y - b * b * y / (t + b * b));
}

double distance_to_polygon(const Vec2& p, std::span<const Vec2> ring) noexcept {
  if (ring.size() >= 3 && point_in_polygon(p, ring)) return 0.0;
  return distance_to_ring(p, ring);
}

void intervals_near_polygon(const PathPiece& piece, std::span<const Vec2> ring, double margin_m, PieceIntervals& out) {
  out.clear();
  if (ring.empty()) return;
  if (boxes_apart(piece.horizontal_bounds(), polygon_bounds(ring), margin_m)) return;
  Candidates cand;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[j];
    const Vec2& b = ring[i];
    const Vec2 e = b - a;
    if (e.squaredNorm() < 1e-24) continue;
    const Vec2 normal = Vec2(-e.y(), e.x()).normalized();
    cross_line(piece, a, normal, 0.0, cand);
    if (margin_m > 0.0) {
      cross_line(piece, a, normal, margin_m, cand);
      cross_line(piece, a, normal, -margin_m, cand);
      // The ends of the offset edges: where the track passes an edge's end line.
      const Vec2 along = e.normalized();
      cross_line(piece, a, along, 0.0, cand);
      cross_line(piece, b, along, 0.0, cand);
      cross_circle(piece, b, margin_m, cand);
    }
  }
  classify(
      piece, cand, [&](const Vec2& q) { return distance_to_polygon(q, ring) <= margin_m; }, out);
}

void intervals_in_circle(const PathPiece& piece, const Vec2& centre, double radius_m, PieceIntervals& out) {
  out.clear();
  const MapBounds circle{centre.x() - radius_m, centre.x() + radius_m, centre.y() - radius_m, centre.y() + radius_m};
  if (boxes_apart(piece.horizontal_bounds(), circle, 0.0)) return;
  Candidates cand;
  cross_circle(piece, centre, radius_m, cand);
  const double r2 = radius_m * radius_m;
  classify(
      piece, cand, [&](const Vec2& q) { return (q - centre).squaredNorm() <= r2; }, out);
}

}  // namespace uavplan
