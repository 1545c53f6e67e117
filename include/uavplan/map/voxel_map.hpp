#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace uavplan {

/// A dense 3D occupancy grid of X x Y x Z voxels (one byte each, x fastest), as used by
/// the Moving AI voxel benchmarks; a 2D grid map is the special case Z = 1. Everything
/// outside [0,X) x [0,Y) x [0,Z) counts as blocked.
class VoxelMap {
 public:
  /// Largest accepted grid, voxels (keeps the byte grid and a search index in memory).
  static constexpr std::size_t max_voxels = std::size_t(1) << 31;

  VoxelMap() = default;
  /// All voxels free. Throws std::invalid_argument for a non-positive or too large size.
  VoxelMap(std::int32_t size_x, std::int32_t size_y, std::int32_t size_z);

  std::int32_t size_x() const noexcept { return nx_; }
  std::int32_t size_y() const noexcept { return ny_; }
  std::int32_t size_z() const noexcept { return nz_; }
  std::size_t voxel_count() const noexcept { return cells_.size(); }
  std::size_t blocked_count() const noexcept { return blocked_; }

  bool in_bounds(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return x >= 0 && y >= 0 && z >= 0 && x < nx_ && y < ny_ && z < nz_;
  }
  /// Checked: outside the grid is blocked.
  bool blocked(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return !in_bounds(x, y, z) || cells_[index(x, y, z)] != 0;
  }
  /// Unchecked: the voxel must be inside.
  bool blocked_unchecked(std::size_t index) const noexcept { return cells_[index] != 0; }
  /// Throws std::out_of_range outside the grid.
  void set_blocked(std::int32_t x, std::int32_t y, std::int32_t z, bool blocked = true);

  std::size_t index(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * std::size_t(nx_) + std::size_t(x);
  }

 private:
  std::int32_t nx_ = 0;
  std::int32_t ny_ = 0;
  std::int32_t nz_ = 0;
  std::vector<std::uint8_t> cells_;
  std::size_t blocked_ = 0;
};

}  // namespace uavplan
