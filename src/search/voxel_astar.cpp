#include "uavplan/search/voxel_astar.hpp"

#include <array>
#include <cmath>

namespace uavplan {

namespace {

constexpr std::uint32_t neighbour_bit(int dx, int dy, int dz) noexcept {
  return std::uint32_t(1) << ((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1));
}

/// For each move, the voxels that must be free: every cell of the unit box it spans
/// except the one it leaves (the target included).
constexpr std::array<std::uint32_t, lattice_move_count> required_free = [] {
  std::array<std::uint32_t, lattice_move_count> need{};
  for (std::size_t m = 0; m < lattice_move_count; ++m) {
    const LatticeMove mv = lattice_moves[m];
    std::uint32_t mask = 0;
    for (int ix = 0; ix <= (mv.dx != 0 ? 1 : 0); ++ix) {
      for (int iy = 0; iy <= (mv.dy != 0 ? 1 : 0); ++iy) {
        for (int iz = 0; iz <= (mv.dz != 0 ? 1 : 0); ++iz) {
          if (ix == 0 && iy == 0 && iz == 0) continue;
          mask |= neighbour_bit(ix * mv.dx, iy * mv.dy, iz * mv.dz);
        }
      }
    }
    need[m] = mask;
  }
  return need;
}();

constexpr std::array<double, 4> length_by_axes = {0.0, 1.0, 1.4142135623730951, 1.7320508075688772};

}  // namespace

double VoxelMovePolicy::move_length(std::size_t move) noexcept {
  return length_by_axes[std::size_t(lattice_moves[move].axes)];
}

std::uint32_t VoxelMovePolicy::blocked_neighbourhood(const LatticeCell& c) const noexcept {
  std::uint32_t occupied = 0;
  const bool interior =
      c.x > 0 && c.y > 0 && c.z > 0 && c.x + 1 < map_.size_x() && c.y + 1 < map_.size_y() && c.z + 1 < map_.size_z();
  if (interior) {
    // No bounds checks away from the border: the hot path of every expansion.
    const std::ptrdiff_t sx = 1;
    const std::ptrdiff_t sy = map_.size_x();
    const std::ptrdiff_t sz = std::ptrdiff_t(map_.size_x()) * map_.size_y();
    const std::ptrdiff_t centre = std::ptrdiff_t(map_.index(c.x, c.y, c.z));
    std::uint32_t bit = 1;
    for (std::ptrdiff_t dz = -1; dz <= 1; ++dz) {
      for (std::ptrdiff_t dy = -1; dy <= 1; ++dy) {
        const std::ptrdiff_t row = centre + dz * sz + dy * sy;
        for (std::ptrdiff_t dx = -1; dx <= 1; ++dx, bit <<= 1) {
          if (map_.blocked_unchecked(std::size_t(row + dx * sx))) occupied |= bit;
        }
      }
    }
    return occupied;
  }
  std::uint32_t bit = 1;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx, bit <<= 1) {
        if (map_.blocked(c.x + dx, c.y + dy, c.z + dz)) occupied |= bit;
      }
    }
  }
  return occupied;
}

std::uint32_t VoxelMovePolicy::allowed_moves(const LatticeCell& c) const noexcept {
  const std::uint32_t occupied = blocked_neighbourhood(c);
  std::uint32_t allowed = 0;
  for (std::size_t m = 0; m < lattice_move_count; ++m) {
    if ((occupied & required_free[m]) == 0) allowed |= std::uint32_t(1) << m;
  }
  return allowed;
}

VoxelPathResult VoxelAStar::solve(const LatticeCell& start, const LatticeCell& goal, const SearchLimits& limits) {
  VoxelPathResult out;
  if (map_.blocked(start.x, start.y, start.z) || map_.blocked(goal.x, goal.y, goal.z)) { return out; }
  const LatticeExtent extent{map_.size_x(), map_.size_y(), map_.size_z()};
  const Lattice26Problem<VoxelMovePolicy> problem(extent, policy_, goal);
  SearchResult<LatticeState> r = search_.run(problem, LatticeState{start, 0.0}, limits);
  out.status = r.status;
  out.stats = r.stats;
  if (r.status == SearchStatus::Found) {
    out.length = r.cost;
    out.path.reserve(r.path.size());
    for (const LatticeState& s : r.path) out.path.push_back(s.cell);
  }
  return out;
}

}  // namespace uavplan
