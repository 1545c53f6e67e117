#pragma once
#include <atomic>
#include <memory>
#include <type_traits>

#include "uavplan/map/height_grid.hpp"

namespace uavplan {

/// Copy on write for a grid that copies of a map share (docs/performance.md, "Maps that
/// share their grids"): the grid `grid` alone holds, copied first if another holder
/// shares it. Safe while other threads copy or drop their own holders of the same grid:
/// a count of one means nobody else can reach it, and the acquire fence orders their
/// last reads, before they let go of it, before our writes.
///
/// A holder may point to const so that reads through it can never write (a stale block
/// summary) by mistake; the grid itself must have been made non-const (make_shared of a
/// HeightGrid), which every grid these holders take is, so writing it once unshared is
/// allowed.
template <class G>
requires std::is_same_v<std::remove_const_t<G>, HeightGrid> HeightGrid& writable(std::shared_ptr<G>& grid) {
  if (grid.use_count() > 1) {
    auto own = std::make_shared<HeightGrid>(*grid);
    HeightGrid& out = *own;
    grid = std::move(own);
    return out;
  }
#if !defined(__SANITIZE_THREAD__)  // ThreadSanitizer does not model fences (GCC refuses them)
  std::atomic_thread_fence(std::memory_order_acquire);
#endif
  return const_cast<HeightGrid&>(*grid);
}

}  // namespace uavplan
