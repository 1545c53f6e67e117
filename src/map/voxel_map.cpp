#include "uavplan/map/voxel_map.hpp"

#include <stdexcept>
#include <string>

namespace uavplan {

VoxelMap::VoxelMap(std::int32_t size_x, std::int32_t size_y, std::int32_t size_z)
    : nx_(size_x), ny_(size_y), nz_(size_z) {
  if (size_x <= 0 || size_y <= 0 || size_z <= 0) { throw std::invalid_argument("voxel map sizes must be positive"); }
  const double count = double(size_x) * double(size_y) * double(size_z);
  if (count > double(max_voxels)) {
    throw std::invalid_argument("voxel map of " + std::to_string(count) + " voxels is larger than the limit of " +
                                std::to_string(max_voxels));
  }
  cells_.assign(std::size_t(count), 0);
}

void VoxelMap::set_blocked(std::int32_t x, std::int32_t y, std::int32_t z, bool blocked) {
  if (!in_bounds(x, y, z)) throw std::out_of_range("voxel outside the map");
  std::uint8_t& cell = cells_[index(x, y, z)];
  const std::uint8_t value = blocked ? 1 : 0;
  if (cell == value) return;
  cell = value;
  if (blocked) {
    ++blocked_;
  } else {
    --blocked_;
  }
}

}  // namespace uavplan
