#include "uavplan/map/height_grid.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "uavplan/core/large_pages.hpp"

namespace uavplan {

double HeightGrid::node_count(const MapBounds& b, double spacing_m) noexcept {
  return (std::floor(b.width_m() / spacing_m) + 2.0) * (std::floor(b.depth_m() / spacing_m) + 2.0);
}

HeightGrid::HeightGrid(const MapBounds& bounds, double spacing_m, double fill_m)
    : bounds_(bounds), spacing_m_(spacing_m) {
  // One node past the far edge when the extent is not a whole number of cells, so that
  // every point inside the bounds lies between nodes.
  columns_ = static_cast<std::size_t>(std::ceil(bounds.width_m() / spacing_m - 1e-9)) + 1;
  rows_ = static_cast<std::size_t>(std::ceil(bounds.depth_m() / spacing_m - 1e-9)) + 1;
  size_storage();  // calloc's zeros, no page touched
  if (std::bit_cast<std::uint64_t>(fill_m) != 0) std::fill(values_.begin(), values_.end(), fill_m);
}

void HeightGrid::size_storage() {
  if (double(columns_) * double(rows_) <= tiled_storage_min_nodes) {
    storage_tile_columns_ = 0;
    values_ = decltype(values_)(columns_ * rows_);
    return;
  }
  storage_tile_columns_ = (columns_ + storage_tile - 1) / storage_tile;
  const std::size_t tile_rows = (rows_ + storage_tile - 1) / storage_tile;
  values_ = decltype(values_)(storage_tile_columns_ * tile_rows * storage_tile * storage_tile);
}

void HeightGrid::prefer_large_pages() noexcept { advise_large_pages(values_.data(), values_.size() * sizeof(double)); }

HeightGrid HeightGrid::zeros_shaped_like(const HeightGrid& other) {
  HeightGrid out;
  out.bounds_ = other.bounds_;
  out.spacing_m_ = other.spacing_m_;
  out.columns_ = other.columns_;
  out.rows_ = other.rows_;
  out.size_storage();
  return out;
}

double HeightGrid::max_node_in(const MapBounds& box) const noexcept {
  std::size_t i0, i1, j0, j1;
  node_range(box, i0, i1, j0, j1);
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) best = std::max(best, at(i, j));
  }
  return best;
}

double HeightGrid::min_node_in(const MapBounds& box) const noexcept {
  std::size_t i0, i1, j0, j1;
  node_range(box, i0, i1, j0, j1);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double v = at(i, j);
      best = v == v ? std::min(best, v) : -std::numeric_limits<double>::infinity();
    }
  }
  return best;
}

void HeightGrid::node_range(const MapBounds& box, std::size_t& i0, std::size_t& i1, std::size_t& j0,
                            std::size_t& j1) const noexcept {
  auto to_index = [this](double offset, std::size_t count, bool up) {
    const double cell = offset / spacing_m_;
    const double r = up ? std::ceil(cell) : std::floor(cell);
    return static_cast<std::size_t>(std::clamp(r, 0.0, double(count - 1)));
  };
  i0 = to_index(box.x_min_m - bounds_.x_min_m, columns_, false);
  i1 = to_index(box.x_max_m - bounds_.x_min_m, columns_, true);
  j0 = to_index(box.y_min_m - bounds_.y_min_m, rows_, false);
  j1 = to_index(box.y_max_m - bounds_.y_min_m, rows_, true);
}

}  // namespace uavplan

// ---- exact maxima along pieces (SPEC §4.1) ----

namespace uavplan {

namespace {

/// Keeps the best value seen and whether it already decides the query.
struct Best {
  PieceExtremum& out;
  const PieceQuery& q;
  /// Returns true when the value is certainly above decide_at: the caller may stop.
  bool see(double u, double v) noexcept {
    if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
    if (v > out.value) {
      out.value = v;
      out.u = u;
    }
    return out.value > q.decide_at;
  }
};

double quadratic(double c0, double c1, double c2, double u) noexcept { return c0 + u * (c1 + u * c2); }

}  // namespace

struct HeightGrid::CellPatch {
  double x0 = 0.0, y0 = 0.0;                  // position of the cell's lower-left node
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;  // h = a + b fx + c fy + d fx fy
  double value(double fx, double fy) const noexcept { return a + b * fx + c * fy + d * fx * fy; }
};

HeightGrid::CellPatch HeightGrid::patch(std::size_t i, std::size_t j) const noexcept {
  const std::size_t i1 = std::min(i + 1, columns_ - 1);
  const std::size_t j1 = std::min(j + 1, rows_ - 1);
  const double h00 = at(i, j), h10 = at(i1, j), h01 = at(i, j1), h11 = at(i1, j1);
  CellPatch p;
  p.x0 = node_x_m(i);
  p.y0 = node_y_m(j);
  p.a = h00;
  p.b = h10 - h00;
  p.c = h01 - h00;
  p.d = h11 - h10 - h01 + h00;
  return p;
}

bool HeightGrid::cell_of(const Vec2& p, std::size_t& i, std::size_t& j) const noexcept {
  const double u = (p.x() - bounds_.x_min_m) / spacing_m_;
  const double v = (p.y() - bounds_.y_min_m) / spacing_m_;
  if (!(u >= 0.0 && v >= 0.0 && u <= double(columns_ - 1) && v <= double(rows_ - 1))) return false;
  i = std::min(static_cast<std::size_t>(u), columns_ >= 2 ? columns_ - 2 : 0);
  j = std::min(static_cast<std::size_t>(v), rows_ >= 2 ? rows_ - 2 : 0);
  return true;
}

void HeightGrid::size_summary() {
  const std::size_t cells_x = columns_ > 1 ? columns_ - 1 : 1;
  const std::size_t cells_y = rows_ > 1 ? rows_ - 1 : 1;
  block_columns_ = (cells_x + summary_block - 1) / summary_block;
  block_rows_ = (cells_y + summary_block - 1) / summary_block;
  block_min_.resize(block_columns_ * block_rows_);
  block_max_.resize(block_columns_ * block_rows_);
}

void HeightGrid::rebuild_summary() {
  size_summary();
  for (std::size_t bj = 0; bj < block_rows_; ++bj) {
    for (std::size_t bi = 0; bi < block_columns_; ++bi) refresh_summary_block(bi, bj);
  }
  summary_stale_ = false;
}

void HeightGrid::clear_summary() {
  size_summary();
  std::fill(block_min_.begin(), block_min_.end(), std::numeric_limits<double>::quiet_NaN());
  std::fill(block_max_.begin(), block_max_.end(), std::numeric_limits<double>::quiet_NaN());
  summary_stale_ = false;
}

void HeightGrid::forget_summary_block(std::size_t bi, std::size_t bj) noexcept {
  block_min_[bj * block_columns_ + bi] = std::numeric_limits<double>::quiet_NaN();
  block_max_[bj * block_columns_ + bi] = std::numeric_limits<double>::quiet_NaN();
}

void HeightGrid::refresh_summary_block(std::size_t bi, std::size_t bj) noexcept {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  // A block bounds its cells, so it takes every node that is a corner of one: nodes
  // b * block to (b + 1) * block along each axis, shared with the next block. Block by
  // block, every node is read about once (node by node it was up to four times).
  const std::size_t j0 = bj * summary_block, j1 = std::min(j0 + summary_block, rows_ - 1);
  const std::size_t i0 = bi * summary_block, i1 = std::min(i0 + summary_block, columns_ - 1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool poisoned = false;  // NaN poisons the block: never a bound below the truth
  for (std::size_t j = j0; j <= j1 && !poisoned; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double v = values_[index(i, j)];  // not at(): a non-const read marks the summary stale
      poisoned |= std::isnan(v);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  block_min_[bj * block_columns_ + bi] = poisoned ? nan : lo;
  block_max_[bj * block_columns_ + bi] = poisoned ? nan : hi;
}

double HeightGrid::block_extreme(const MapBounds& box, double fs) const noexcept {
  constexpr double unknown = std::numeric_limits<double>::infinity();
  if (summary_stale_ || block_max_.empty()) return unknown;
  if (!(box.x_min_m <= box.x_max_m && box.y_min_m <= box.y_max_m)) return unknown;  // also NaN
  const double block_m = spacing_m_ * double(summary_block);
  // Every block the box touches: a few blocks for a planner's edge.
  const double fx0 = (box.x_min_m - bounds_.x_min_m) / block_m;
  const double fx1 = (box.x_max_m - bounds_.x_min_m) / block_m;
  const double fy0 = (box.y_min_m - bounds_.y_min_m) / block_m;
  const double fy1 = (box.y_max_m - bounds_.y_min_m) / block_m;
  if (!(fx0 >= 0.0 && fy0 >= 0.0 && fx1 < double(block_columns_) && fy1 < double(block_rows_))) return unknown;
  const auto i0 = static_cast<std::size_t>(fx0), i1 = static_cast<std::size_t>(fx1);
  const auto j0 = static_cast<std::size_t>(fy0), j1 = static_cast<std::size_t>(fy1);
  if ((i1 - i0 + 1) * (j1 - j0 + 1) > max_summary_blocks) return unknown;  // a long piece: walk it
  double field = -unknown;
  for (std::size_t j = j0; j <= j1; ++j) {
    for (std::size_t i = i0; i <= i1; ++i) {
      const double v = fs > 0.0 ? fs * block_max_[j * block_columns_ + i] : fs * block_min_[j * block_columns_ + i];
      if (std::isnan(v)) return unknown;
      field = std::max(field, v);
    }
  }
  return field;
}

double HeightGrid::summary_max_in(const MapBounds& box) const noexcept { return block_extreme(box, 1.0); }

double HeightGrid::summary_bound(const PathPiece& piece, double fs, double zs) const noexcept {
  const double field = block_extreme(piece.horizontal_bounds(), fs);
  if (field == std::numeric_limits<double>::infinity()) return field;
  double z_min, z_max;
  piece.z.range(0.0, 1.0, z_min, z_max);
  return field + (zs > 0.0 ? zs * z_max : zs * z_min);
}

PieceExtremum HeightGrid::max_on_piece(const PathPiece& piece, double field_sign, double altitude_sign,
                                       const PieceQuery& query) const noexcept {
  PieceExtremum best;
  if (values_.empty()) return best;
  if (!query.precise) {
    // A decision: when the blocks the piece crosses cannot reach the threshold, that is the
    // answer (an upper bound, as decisions may return).
    const double bound = summary_bound(piece, field_sign, altitude_sign);
    if (bound <= query.decide_at) {
      best.value = bound;
      return best;
    }
  }
  if (piece.is_arc()) {
    max_on_arc(piece, field_sign, altitude_sign, query, best);
  } else {
    max_on_line(piece, field_sign, altitude_sign, query, best);
  }
  return best;
}

void HeightGrid::max_on_line(const PathPiece& piece, double fs, double zs, const PieceQuery& q,
                             PieceExtremum& out) const noexcept {
  Best best{out, q};
  const Vec2 a = piece.from;
  const Vec2 d = piece.to - piece.from;
  const double s = spacing_m_;
  const double z0 = zs * piece.z.c0, z1 = zs * piece.z.c1, z2 = zs * piece.z.c2;

  // Grid lines crossed, generated in increasing u along each axis and merged.
  struct Axis {
    double origin, start, delta, first = 0.0;
    long k = 0, step = 0, count = 0;
    void setup(double o, double st, double dl, double spacing, long lines) {
      origin = o;
      start = st;
      delta = dl;
      if (std::abs(dl) < 1e-12) return;
      const double f0 = (st - o) / spacing;
      const double f1 = (st + dl - o) / spacing;
      long lo = static_cast<long>(std::floor(std::min(f0, f1))) + 1;
      long hi = static_cast<long>(std::ceil(std::max(f0, f1))) - 1;
      lo = std::max(lo, 0L);
      hi = std::min(hi, lines - 1);
      if (hi < lo) return;
      count = hi - lo + 1;
      step = dl > 0.0 ? 1 : -1;
      k = dl > 0.0 ? lo : hi;
    }
    double next_u(double spacing) const noexcept {
      return count > 0 ? (origin + double(k) * spacing - start) / delta : 2.0;
    }
    void pop() noexcept {
      k += step;
      --count;
    }
  };
  Axis ax, ay;
  ax.setup(bounds_.x_min_m, a.x(), d.x(), s, long(columns_));
  ay.setup(bounds_.y_min_m, a.y(), d.y(), s, long(rows_));

  double u0 = 0.0;
  while (u0 < 1.0) {
    const double ux = ax.next_u(s);
    const double uy = ay.next_u(s);
    double u1 = std::min({ux, uy, 1.0});
    if (ux <= u1) ax.pop();
    if (uy <= u1) ay.pop();
    u1 = std::clamp(u1, u0, 1.0);
    if (u1 <= u0 && u1 < 1.0) continue;
    const double um = 0.5 * (u0 + u1);
    std::size_t i, j;
    if (!cell_of(a + um * d, i, j)) {
      // Outside the grid (and so outside the map: reported as out of bounds); the clamped
      // field is sampled at the ends and middle.
      for (const double u : {u0, um, u1}) {
        const Vec2 p = a + u * d;
        if (best.see(u, fs * bilinear(p.x(), p.y()) + quadratic(z0, z1, z2, u))) return;
      }
    } else {
      const CellPatch c = patch(i, j);
      // fx = al0 + al1 u, fy = be0 + be1 u inside this cell.
      const double al0 = (a.x() - c.x0) / s, al1 = d.x() / s;
      const double be0 = (a.y() - c.y0) / s, be1 = d.y() / s;
      const double g0 = fs * (c.a + c.b * al0 + c.c * be0 + c.d * al0 * be0) + z0;
      const double g1 = fs * (c.b * al1 + c.c * be1 + c.d * (al0 * be1 + al1 * be0)) + z1;
      const double g2 = fs * c.d * al1 * be1 + z2;
      if (best.see(u0, quadratic(g0, g1, g2, u0))) return;
      if (best.see(u1, quadratic(g0, g1, g2, u1))) return;
      if (g2 < 0.0) {
        const double uv = -g1 / (2.0 * g2);
        if (uv > u0 && uv < u1 && best.see(uv, quadratic(g0, g1, g2, uv))) return;
      }
    }
    if (u1 >= 1.0) break;
    u0 = u1;
  }
}

void HeightGrid::max_on_arc(const PathPiece& piece, double fs, double zs, const PieceQuery& q,
                            PieceExtremum& out) const noexcept {
  const double R = piece.radius_m;
  const double sweep = piece.sweep_rad;
  if (!(R > 0.0) || std::abs(sweep) < 1e-12) {
    max_on_line(PathPiece::line(piece.at(0.0), piece.at(1.0), piece.leg), fs, zs, q, out);
    return;
  }
  // Parameters where the arc crosses a grid line; a long arc on a fine grid is split.
  constexpr std::size_t capacity = 254;
  std::array<double, capacity + 2> cuts;
  std::size_t n = 0;
  bool overflow = false;
  auto add = [&](double ang) {
    const double u = piece.arc_parameter(ang);
    if (u < 0.0) return;
    if (n == capacity) {
      overflow = true;
      return;
    }
    cuts[n++] = u;
  };
  const Vec2 c = piece.centre;
  const double s = spacing_m_;
  const auto lines_between = [&](double lo_m, double hi_m, double origin, std::size_t count, auto&& f) {
    long lo = static_cast<long>(std::ceil((lo_m - origin) / s));
    long hi = static_cast<long>(std::floor((hi_m - origin) / s));
    lo = std::max(lo, 0L);
    hi = std::min(hi, long(count) - 1);
    for (long k = lo; k <= hi && !overflow; ++k) f(origin + double(k) * s);
  };
  const MapBounds box = piece.horizontal_bounds();
  lines_between(box.x_min_m, box.x_max_m, bounds_.x_min_m, columns_, [&](double x) {
    const double alpha = std::acos(std::clamp((x - c.x()) / R, -1.0, 1.0));
    add(alpha);
    add(-alpha);
  });
  lines_between(box.y_min_m, box.y_max_m, bounds_.y_min_m, rows_, [&](double y) {
    const double beta = std::asin(std::clamp((y - c.y()) / R, -1.0, 1.0));
    add(beta);
    add(std::numbers::pi - beta);
  });
  if (overflow) {
    max_on_arc(piece.sub_piece(0.0, 0.5), fs, zs, q, out);
    if (out.value > q.decide_at) return;
    PieceExtremum second;
    max_on_arc(piece.sub_piece(0.5, 1.0), fs, zs, q, second);
    if (second.value > out.value) out = {second.value, 0.5 + 0.5 * second.u, second.building};
    return;
  }
  cuts[n++] = 0.0;
  cuts[n++] = 1.0;
  std::sort(cuts.begin(), cuts.begin() + static_cast<std::ptrdiff_t>(n));

  Best best{out, q};
  double upper = -std::numeric_limits<double>::infinity();
  const double rs = R / s;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double u0 = cuts[k];
    const double u1 = cuts[k + 1];
    if (u1 <= u0) continue;
    std::size_t i, j;
    const double um = 0.5 * (u0 + u1);
    if (!cell_of(piece.horizontal_at(um), i, j)) {
      for (const double u : {u0, um, u1}) {
        const Vec2 p = piece.horizontal_at(u);
        if (best.see(u, fs * bilinear(p.x(), p.y()) + zs * piece.z.at(u))) return;
      }
      continue;
    }
    const CellPatch cp = patch(i, j);
    auto g = [&](double u) {
      const Vec2 p = piece.horizontal_at(u);
      return fs * cp.value((p.x() - cp.x0) / s, (p.y() - cp.y0) / s) + zs * piece.z.at(u);
    };
    // |g''(u)| <= M: the bilinear patch along the circle (fx, fy in [0, 1] in the cell)
    // and the altitude polynomial.
    const double h2 = (std::abs(cp.b) + std::abs(cp.c) + 2.0 * std::abs(cp.d)) * rs + std::abs(cp.d) * rs * rs;
    const double M = sweep * sweep * h2 * std::abs(fs) + 2.0 * std::abs(piece.z.c2 * zs);
    struct Span {
      double u0, u1, g0, g1;
    };
    std::array<Span, 64> stack;
    std::size_t top = 0;
    stack[top++] = {u0, u1, g(u0), g(u1)};
    while (top > 0) {
      const Span sp = stack[--top];
      if (best.see(sp.u0, sp.g0) || best.see(sp.u1, sp.g1)) return;
      const double du = sp.u1 - sp.u0;
      const double ends = std::max(sp.g0, sp.g1);
      const double bound = ends + M * du * du / 8.0;
      if (!(bound > out.value)) continue;  // cannot beat what is already seen
      const bool tight = bound - ends <= PieceQuery::arc_tolerance_m;
      const bool decided = !q.precise && bound <= q.decide_at;
      if (tight || decided || top + 2 > stack.size() || du < 1e-12) {
        upper = std::max(upper, bound);
        continue;
      }
      const double mid = 0.5 * (sp.u0 + sp.u1);
      const double gm = g(mid);
      stack[top++] = {sp.u0, mid, sp.g0, gm};
      stack[top++] = {mid, sp.u1, gm, sp.g1};
    }
  }
  // What was bounded but not evaluated counts too: the result never under-states.
  if (upper > out.value) out.value = upper;
}

}  // namespace uavplan
