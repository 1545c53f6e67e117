#pragma once
#include <cstddef>

namespace uavplan {

/// Asks the kernel to back the 2 MB-aligned pieces of [data, data + bytes) with 2 MB pages
/// (Linux transparent huge pages; in "madvise" mode they come only where asked for). A
/// buffer about to be written whole then takes one page fault per 2 MB instead of one per
/// 4 KB: on this project's VMs a minor fault costs about 9 microseconds, so a 32 MB grid's
/// 8,000 faults cost 75 ms (docs/real-terrain.md, "Large areas"). A hint: where the system
/// has no huge pages or refuses, nothing changes. Not for a buffer written in a few places,
/// as a huge page once touched is resident whole.
void advise_large_pages(void* data, std::size_t bytes) noexcept;

}  // namespace uavplan
