#pragma once
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "uavplan/map/voxel_map.hpp"
#include "uavplan/search/best_first_search.hpp"
#include "uavplan/search/lattice26.hpp"

namespace uavplan {

/// The Moving AI voxel rules as a lattice policy: 26-connected moves of cost 1, sqrt 2 and
/// sqrt 3, no corner cutting (every voxel of the unit box spanned by a move must be free:
/// a face diagonal needs its 2 cardinal neighbours, a body diagonal its 3 cardinal and 3
/// face-diagonal neighbours), and the 3D-octile heuristic.
class VoxelMovePolicy {
 public:
  explicit VoxelMovePolicy(const VoxelMap& map) noexcept : map_(map) {}

  std::uint32_t allowed_moves(const LatticeCell& c) const noexcept;
  std::optional<LatticeEdge> edge(const LatticeState& /*from*/, const LatticeCell& /*to*/,
                                  std::size_t move) const noexcept {
    return LatticeEdge{move_length(move), move_length(move)};
  }
  double heuristic(const LatticeCell& c, const LatticeCell& goal) const noexcept { return octile_distance_3d(c, goal); }

  /// 1, sqrt 2 or sqrt 3.
  static double move_length(std::size_t move) noexcept;

 private:
  /// Bit (dz+1)*9 + (dy+1)*3 + (dx+1) set when that neighbour is blocked.
  std::uint32_t blocked_neighbourhood(const LatticeCell& c) const noexcept;

  const VoxelMap& map_;
};

struct VoxelPathResult {
  SearchStatus status = SearchStatus::Exhausted;
  /// Path length in voxel units; infinity unless Found.
  double length = std::numeric_limits<double>::infinity();
  std::vector<LatticeCell> path;  ///< start .. goal when Found
  SearchStats stats;

  bool found() const noexcept { return status == SearchStatus::Found; }
};

/// Optimal 26-connected A* on a voxel map (and on 2D grid maps, as Z = 1 voxel maps: the
/// same rules reduce to 8-connected moves without corner cutting). Reuses its search
/// workspace between solve() calls, so a benchmark of many problems does not allocate once
/// warm. Not thread-safe: use one instance per thread.
class VoxelAStar {
 public:
  explicit VoxelAStar(const VoxelMap& map) : map_(map), policy_(map) {}

  /// A blocked (or outside) start or goal gives Exhausted with no path.
  VoxelPathResult solve(const LatticeCell& start, const LatticeCell& goal, const SearchLimits& limits = {});

 private:
  const VoxelMap& map_;
  VoxelMovePolicy policy_;
  BestFirstSearch<Lattice26Problem<VoxelMovePolicy>> search_;
};

}  // namespace uavplan
