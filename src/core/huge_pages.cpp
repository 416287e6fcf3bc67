// Big blocks for HugePageAllocator, and the blocks kept after they are freed.
//
// Whether glibc hands a freed big block back to the kernel depends on the thread that allocated it
// and on its heap's history (mmap threshold, trimming), so a rebuild of the same scene ran either
// on memory already mapped or on fresh pages, from one process to the next: the armadillo's ray
// caster build took 8.5 or 16 ms, flattening 0.5 or 3.7 ms of it. Here a freed block goes into a
// small pool instead and the next request of the same rounded size takes it back. Its pages are
// given to the kernel with MADV_FREE, which takes them only when memory runs short: until then a
// write finds them mapped (no fault, nothing zeroed), and the pool never holds memory the machine
// needs elsewhere.
#include "core/huge_pages.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <mutex>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vsd {

namespace {

size_t rounded(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// Under AddressSanitizer blocks are not kept, so that a use after free is still caught.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kKeep = false;
#else
constexpr bool kKeep = true;
#endif

class Pool {
 public:
  // At most an eighth of the machine's memory and 1 GiB: enough for the arrays of a scene of a few
  // million triangles.
  Pool() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    const size_t physical = pages > 0 && page > 0 ? size_t(pages) * size_t(page) : 0;
    limit_ = std::min(size_t(1) << 30, physical / 8);
  }

  // A kept block of exactly `size` bytes (the most recently freed), or nullptr.
  void* take(size_t size) {
    const std::lock_guard lock(mutex_);
    for (size_t i = blocks_.size(); i-- > 0;) {
      if (blocks_[i].size != size) continue;
      void* p = blocks_[i].p;
      blocks_.erase(blocks_.begin() + std::ptrdiff_t(i));
      kept_ -= size;
      return p;
    }
    return nullptr;
  }

  // Keeps the block if it fits, freeing the oldest kept ones to make room; frees it otherwise.
  void keep(void* p, size_t size) {
    if (!kKeep || size > limit_) {
      std::free(p);
      return;
    }
#if defined(__linux__) && defined(MADV_FREE)
    madvise(p, size, MADV_FREE);  // before it can be taken again: after, it may be in use
#endif
    std::vector<void*> evicted;
    {
      const std::lock_guard lock(mutex_);
      size_t drop = 0;
      while (kept_ + size > limit_) {
        kept_ -= blocks_[drop].size;
        evicted.push_back(blocks_[drop++].p);
      }
      blocks_.erase(blocks_.begin(), blocks_.begin() + std::ptrdiff_t(drop));
      blocks_.push_back({p, size});
      kept_ += size;
    }
    for (void* e : evicted) std::free(e);
  }

 private:
  struct Block {
    void* p;
    size_t size;
  };
  std::mutex mutex_;
  std::vector<Block> blocks_;  // oldest first
  size_t kept_ = 0, limit_ = 0;
};

// Never destroyed: arrays in static objects may be freed after it would have been.
Pool& pool() {
  static Pool* const p = new Pool;
  return *p;
}

}  // namespace

void* allocate_huge(size_t bytes) {
  const size_t size = rounded(bytes);
  if (void* p = pool().take(size)) return p;
  void* p = std::aligned_alloc(kHugePage, size);
  if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, size, MADV_HUGEPAGE);  // advice only: without huge pages it still works
#endif
  return p;
}

void deallocate_huge(void* p, size_t bytes) { pool().keep(p, rounded(bytes)); }

}  // namespace vsd
