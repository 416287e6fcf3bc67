// An allocator for big arrays (flattened scenes, primitives, BVH nodes, build scratch): blocks of
// 256 KiB and more are rounded up to whole 2 MiB pages and marked for transparent huge pages,
// because first-touch page faults of 4 KiB pages otherwise cost about as much as the BVH build
// itself (measured: ~10 us each in a VM). Smaller blocks come from operator new as usual.
// resize() default-initialises: elements of trivial types (BVH nodes, indices, positions) are left
// unwritten for the caller to fill, so a big array is not first zeroed on one thread and then
// written again; its pages are first touched by the (parallel) code that fills it.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vsd {

// construct() without arguments default-initialises: a trivial element is left unwritten for the
// code that fills it (std::allocator would zero it first).
struct DefaultInitConstruct {
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(p)) U;
    } else {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  }
};

// std::allocator's memory with default-initialising construct(): for arrays of any size that are
// filled right after they grow, where whole huge pages would waste memory (many per-chunk
// arrays of a megabyte or so).
template <class T>
struct DefaultInitAllocator : std::allocator<T>, DefaultInitConstruct {
  using value_type = T;
  DefaultInitAllocator() = default;
  template <class U>
  explicit DefaultInitAllocator(const DefaultInitAllocator<U>&) {}
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  using DefaultInitConstruct::construct;
};

template <class T>
struct HugePageAllocator : DefaultInitConstruct {
  using value_type = T;
  static constexpr size_t kHuge = size_t(1) << 21;
  static constexpr size_t kThreshold = size_t(1) << 18;

  HugePageAllocator() = default;
  template <class U>
  explicit HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kThreshold)
      return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
    const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without huge pages it still works
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kThreshold) {
      ::operator delete(p, std::align_val_t(alignof(T)));
    } else {
      std::free(p);
    }
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace vsd
