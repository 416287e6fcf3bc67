// An allocator for big arrays (flattened scenes, primitives, BVH nodes, build scratch): blocks of
// 256 KiB and more are rounded up to whole 2 MiB pages and marked for transparent huge pages,
// because first-touch page faults of 4 KiB pages otherwise cost about as much as the BVH build
// itself (measured: ~10 us each in a VM). Smaller blocks come from operator new as usual.
// A freed big block is kept for the next request of its size (huge_pages.cpp), so a rebuild or a
// new frame of the same scene runs on memory already mapped rather than faulting it in again.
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

namespace vsd {

// Blocks of kHugeThreshold bytes or more, rounded up to whole 2 MiB pages (huge_pages.cpp).
constexpr size_t kHugePage = size_t(1) << 21;
constexpr size_t kHugeThreshold = size_t(1) << 18;
void* allocate_huge(size_t bytes);
void deallocate_huge(void* p, size_t bytes);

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

  HugePageAllocator() = default;
  template <class U>
  explicit HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugeThreshold)
      return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
    return static_cast<T*>(allocate_huge(bytes));
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kHugeThreshold) {
      ::operator delete(p, std::align_val_t(alignof(T)));
    } else {
      deallocate_huge(p, n * sizeof(T));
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
