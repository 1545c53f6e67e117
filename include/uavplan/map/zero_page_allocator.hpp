#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>

namespace uavplan {

/// An allocator for vectors of arithmetic values whose memory comes from calloc and whose
/// elements are left as calloc gave them: zero. A large block comes from pages the kernel
/// maps on first touch, so a grid that is written only where it is read (a lazily dilated
/// floor, a threat layer) costs page faults only there; with std::allocator the vector's
/// value-initialisation touches every page (on this project's VMs a minor fault costs
/// several microseconds; docs/performance.md, "Maps that share their grids"). That a large
/// block comes untouched is glibc's way (fresh pages above its mmap threshold, whose
/// memset calloc skips); elsewhere the result is the same, only the faults differ.
/// Only for types whose all-zero bytes are the value zero (IEEE doubles, integers).
template <class T>
struct ZeroPageAllocator {
  static_assert(std::is_arithmetic_v<T>, "all-zero bytes must be the value zero");
  using value_type = T;

  ZeroPageAllocator() noexcept = default;
  template <class U>
  ZeroPageAllocator(const ZeroPageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n == 0) n = 1;
    void* p = std::calloc(n, sizeof(T));
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }

  /// Value-initialisation does nothing: calloc's zero bytes already are the elements (an
  /// implicit-lifetime type's objects begin in storage calloc returns, holding the value
  /// its zero bytes represent). A placement new would leave them indeterminate instead.
  /// HeightGrid only ever sizes a fresh vector this way.
  template <class U>
  void construct(U*) noexcept {
    static_assert(std::is_trivially_default_constructible_v<U>);
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  friend bool operator==(const ZeroPageAllocator&, const ZeroPageAllocator&) noexcept { return true; }
};

}  // namespace uavplan
