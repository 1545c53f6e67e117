#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>

namespace uavplan {

/// Asks the kernel to back the 2 MB-aligned pieces of [data, data + bytes) with 2 MB pages
/// (Linux transparent huge pages; in "madvise" mode they come only where asked for). A
/// buffer about to be written whole then takes one page fault per 2 MB instead of one per
/// 4 KB, and on this project's VMs a minor fault costs several microseconds: writing the
/// Finnish corridor's ground at 100 m took 8,000 of them (docs/real-terrain.md, "Large
/// areas"). A hint: where the system has no huge pages or refuses, nothing changes. Not for
/// a buffer written in a few places, as a huge page once touched is resident whole.
void advise_large_pages(void* data, std::size_t bytes) noexcept;

inline constexpr std::size_t large_page_bytes = std::size_t{2} << 20;

/// An allocator for vectors of trivial values that are written whole after they are sized
/// (a raster window, a lattice): a block of 2 MB or more starts on a 2 MB boundary, is a
/// whole number of 2 MB pages and asks for them (advise_large_pages), and sizing a vector
/// leaves its elements for the writer (default-initialised: no pass of zeros touching every
/// page first).
template <class T>
struct LargePageAllocator {
  static_assert(std::is_trivially_default_constructible_v<T>);
  using value_type = T;

  LargePageAllocator() noexcept = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = std::max<std::size_t>(1, n * sizeof(T));
    void* p = nullptr;
    if (bytes < large_page_bytes) {
      p = std::malloc(bytes);
    } else {
      const std::size_t whole_pages = (bytes + large_page_bytes - 1) / large_page_bytes * large_page_bytes;
      p = std::aligned_alloc(large_page_bytes, whole_pages);
      if (p != nullptr) advise_large_pages(p, whole_pages);
    }
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }

  template <class U>
  void construct(U*) noexcept {}
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  friend bool operator==(const LargePageAllocator&, const LargePageAllocator&) noexcept { return true; }
};

}  // namespace uavplan
