#pragma once
#include <atomic>
#include <memory>

#include "uavplan/map/height_grid.hpp"

namespace uavplan {

/// Copy on write for a grid that copies of a map share (docs/performance.md, "Maps that
/// share their grids"): the grid `grid` alone holds, copied first if another holder
/// shares it. Safe while other threads copy or drop their own holders of the same grid:
/// a count of one means nobody else can reach it, and the acquire fence orders their
/// last reads, before they let go of it, before our writes.
inline HeightGrid& writable(std::shared_ptr<HeightGrid>& grid) {
  if (grid.use_count() > 1) {
    grid = std::make_shared<HeightGrid>(*grid);
  } else {
#if !defined(__SANITIZE_THREAD__)  // ThreadSanitizer does not model fences (GCC refuses them)
    std::atomic_thread_fence(std::memory_order_acquire);
#endif
  }
  return *grid;
}

}  // namespace uavplan
