#pragma once
// The 26-connected lattice as a BestFirstSearch problem. The lattice owns what every 3D
// grid search shares (cells, packed keys, the 26 moves, bounds); a policy decides which
// moves are legal and what they cost. The Moving AI voxel benchmark and the terrain grid
// planner are two policies over this one problem type.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <cstdlib>
#include <optional>
#include <utility>

namespace uavplan {

/// Integer lattice coordinates.
struct LatticeCell {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  friend bool operator==(const LatticeCell&, const LatticeCell&) = default;
};

/// Search state: a cell and the geometric length of the path that reached it (the range
/// bound needs it; it is not part of the key, so the best-cost arrival's length is kept).
struct LatticeState {
  LatticeCell cell;
  double length_m = 0.0;
};

/// Extent of a lattice: cells [0, nx) x [0, ny) x [0, nz).
struct LatticeExtent {
  std::int32_t nx = 0;
  std::int32_t ny = 0;
  std::int32_t nz = 0;

  bool contains(const LatticeCell& c) const noexcept {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < nx && c.y < ny && c.z < nz;
  }
  std::size_t count() const noexcept { return std::size_t(nx) * std::size_t(ny) * std::size_t(nz); }
  /// x fastest, then y, then z.
  std::size_t index(const LatticeCell& c) const noexcept {
    return (std::size_t(c.z) * std::size_t(ny) + std::size_t(c.y)) * std::size_t(nx) + std::size_t(c.x);
  }
};

/// One of the 26 unit moves.
struct LatticeMove {
  std::int8_t dx;
  std::int8_t dy;
  std::int8_t dz;
  /// How many axes change: 1 (face), 2 (edge / face diagonal) or 3 (body diagonal).
  std::int8_t axes;
};

inline constexpr std::size_t lattice_move_count = 26;

/// The 26 moves, in a fixed order (dz, dy, dx each from -1 to 1, the null move left out).
inline constexpr std::array<LatticeMove, lattice_move_count> lattice_moves = [] {
  std::array<LatticeMove, lattice_move_count> moves{};
  std::size_t i = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        moves[i++] = LatticeMove{std::int8_t(dx), std::int8_t(dy), std::int8_t(dz), std::int8_t(axes)};
      }
    }
  }
  return moves;
}();

inline LatticeCell step(const LatticeCell& c, const LatticeMove& m) noexcept {
  return LatticeCell{c.x + m.dx, c.y + m.dy, c.z + m.dz};
}

/// Cost and geometric length of one lattice edge.
struct LatticeEdge {
  double cost = 0.0;
  double length_m = 0.0;
};

/// What a lattice policy supplies:
///  - allowed_moves(cell): bit m set when move m may be legal (a cheap prefilter; the
///    lattice already drops moves that leave the extent);
///  - edge(from_state, to_cell, m): the edge if it is legal, else nullopt;
///  - heuristic(cell, goal): an admissible estimate of the remaining cost.
template <class P>
concept LatticePolicy = requires(const P& p, const LatticeState& s, const LatticeCell& c, std::size_t m) {
  { p.allowed_moves(c) } -> std::convertible_to<std::uint32_t>;
  { p.edge(s, c, m) } -> std::convertible_to<std::optional<LatticeEdge>>;
  { p.heuristic(c, c) } -> std::convertible_to<double>;
};

/// The BestFirstSearch problem over a lattice, for one goal cell. Keys are the packed cell
/// index, and the problem offers the dense index so the search uses a flat array.
template <LatticePolicy Policy>
class Lattice26Problem {
 public:
  using State = LatticeState;
  using Key = std::uint64_t;
  using KeyHash = std::hash<std::uint64_t>;

  Lattice26Problem(LatticeExtent extent, const Policy& policy, LatticeCell goal)
      : extent_(extent), policy_(policy), goal_(goal) {}

  Key key(const State& s) const noexcept { return Key(extent_.index(s.cell)); }
  std::size_t index(const State& s) const noexcept { return extent_.index(s.cell); }
  std::size_t index_count() const noexcept { return extent_.count(); }
  double heuristic(const State& s) const { return policy_.heuristic(s.cell, goal_); }
  bool is_goal(const State& s) const noexcept { return s.cell == goal_; }

  template <class Emit>
  void expand(const State& s, Emit&& emit) const {
    expand(s, emit, [](const State&) { return false; });
  }

  /// The search passes is_closed so edges into closed cells are never evaluated (the
  /// terrain policy's edges sample the map, the dominant cost of a terrain search).
  template <class Emit, class IsClosed>
  void expand(const State& s, Emit&& emit, IsClosed&& is_closed) const {
    const std::uint32_t allowed = policy_.allowed_moves(s.cell);
    for (std::size_t m = 0; m < lattice_move_count; ++m) {
      if (((allowed >> m) & 1u) == 0) continue;
      const LatticeCell next = step(s.cell, lattice_moves[m]);
      if (!extent_.contains(next) || is_closed(State{next, 0.0})) continue;
      if (const std::optional<LatticeEdge> e = policy_.edge(s, next, m)) {
        emit(State{next, s.length_m + e->length_m}, e->cost);
      }
    }
  }

  const LatticeExtent& extent() const noexcept { return extent_; }
  const LatticeCell& goal() const noexcept { return goal_; }

 private:
  LatticeExtent extent_;
  const Policy& policy_;
  LatticeCell goal_;
};

/// The 3D octile distance on a unit lattice with costs 1, sqrt 2, sqrt 3: the exact
/// obstacle-free 26-connected distance, hence admissible and consistent.
inline double octile_distance_3d(const LatticeCell& a, const LatticeCell& b) noexcept {
  std::int32_t d[3] = {std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)};
  if (d[0] > d[1]) std::swap(d[0], d[1]);
  if (d[1] > d[2]) std::swap(d[1], d[2]);
  if (d[0] > d[1]) std::swap(d[0], d[1]);
  const double sqrt2 = 1.4142135623730951;
  const double sqrt3 = 1.7320508075688772;
  return sqrt3 * d[0] + sqrt2 * (d[1] - d[0]) + double(d[2] - d[1]);
}

}  // namespace uavplan
