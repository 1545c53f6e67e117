#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "uavplan/core/map_bounds.hpp"
#include "uavplan/core/vec.hpp"

namespace uavplan {

struct PlanningProblem;

/// An obstacle-aware lower bound on the horizontal length of any path from a point to the
/// goal, for the sparse search's heuristic (SPEC §6.1 asks for an admissible h).
///
/// A column of the map is *blocked* when no altitude in it can be flown: the configuration-
/// space floor's lower bound (clearance_floor_bounds.hpp; on an EquivalentDigitalMap,
/// other maps get no grid) plus the required
/// clearance is above an above-datum ceiling everywhere in a square cell. Every point of a
/// search edge, and of the path the validator certifies, lies in an unblocked cell.
/// Dijkstra from the goal runs over the corners of the cells, 8-connected (a side where
/// one of its two cells is free, a diagonal across a free cell), edge weight its length.
///
/// Why it is admissible: the shortest path inside the union of free cells bends only at
/// cell corners, and the Bresenham walk along each of its straight pieces uses only
/// allowed lattice edges, so the lattice distance of a corner c to a corner g' of the
/// goal's cell is at most k = sqrt(4 - 2 sqrt 2) (1.0824, the worst octile/Euclidean
/// ratio) times the free-space distance D(c) + |g - g'|. Dijkstra is seeded with
/// -k |g - g'| at the goal's corners, so its result L(c) <= k D(c). A point p in a free
/// cell sees each corner of it along a straight line inside the cell, hence
///     horizontal length from p >= max over its cell's corners c of L(c) / k - |p - c|,
/// a maximum of 1-Lipschitz functions of p: consistent as well as admissible.
/// lower_bound_m() never returns less than the straight line.
/// Cells outside the region of the range bound (|p - start| + |p - goal| <= l_max, an
/// ellipse no search edge leaves) are blocked too. Threats and zones added later only
/// block more, so an older grid stays a lower bound; it is rebuilt per plan anyway.
class CostToGoGrid {
 public:
  /// Most corners a grid gets; the cell grows with the area to stay within it.
  static constexpr std::size_t max_corners = 40'000;

  /// Builds the grid for one query; active() is false where it cannot help (no
  /// above-datum ceiling, nothing blocked, the goal in a blocked cell).
  void build(const PlanningProblem& problem);

  bool active() const noexcept { return active_; }
  /// Lower bound, metres, of the horizontal length of any feasible path from p to the
  /// goal: at least the straight line; +infinity when p provably cannot reach it.
  double lower_bound_m(const Vec3& p) const noexcept;

  double cell_m() const noexcept { return cell_m_; }
  std::size_t blocked_cells() const noexcept { return blocked_count_; }

 private:
  std::size_t corner(std::size_t i, std::size_t j) const noexcept { return j * (columns_ + 1) + i; }
  bool cell_free(std::ptrdiff_t i, std::ptrdiff_t j) const noexcept;
  void run_dijkstra(std::size_t goal_i, std::size_t goal_j);

  bool active_ = false;
  Vec2 goal_{0.0, 0.0};
  double x0_m_ = 0.0;
  double y0_m_ = 0.0;
  double cell_m_ = 1.0;
  std::size_t columns_ = 0;  ///< cells along x
  std::size_t rows_ = 0;
  std::size_t blocked_count_ = 0;
  std::vector<double> floor_bound_m_;  ///< per cell
  std::vector<std::uint8_t> free_;     ///< per cell
  std::vector<double> distance_m_;     ///< per corner: L(c) / k
  std::vector<std::pair<double, std::uint32_t>> heap_;
};

}  // namespace uavplan
