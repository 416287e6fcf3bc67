// The big-block allocator: freed blocks are kept for the next request of their size, and blocks
// handed between threads stay whole.
#include "core/huge_pages.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cstdint>

namespace vsd {
namespace {

// Under AddressSanitizer nothing is kept, so that a use after free is still caught: the freed
// block goes back to ASan, whose quarantine does not hand it out again at once.
TEST(HugePages, NothingIsKeptUnderAddressSanitizer) {
#if !defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "only under AddressSanitizer";
#else
  const size_t bytes = 4 * kHugePage;
  void* first = allocate_huge(bytes);
  deallocate_huge(first, bytes);
  void* again = allocate_huge(bytes);
  EXPECT_NE(again, first);
  deallocate_huge(again, bytes);
#endif
}

TEST(HugePages, AFreedBlockServesTheNextRequestOfItsSize) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "blocks are not kept under AddressSanitizer, so that a use after free is caught";
#else
  const size_t bytes = 3 * kHugePage + 12345;  // rounded up to four pages
  void* first = allocate_huge(bytes);
  static_cast<char*>(first)[bytes - 1] = 1;
  deallocate_huge(first, bytes);
  // A request of another rounded size does not take it...
  void* other = allocate_huge(6 * kHugePage);
  EXPECT_NE(other, first);
  // ...one of the same rounded size does, and can write all of it.
  void* again = allocate_huge(4 * kHugePage - 1);
  EXPECT_EQ(again, first);
  static_cast<char*>(again)[4 * kHugePage - 2] = 2;
  void* fresh = allocate_huge(bytes);  // the only kept block of that size is in use
  EXPECT_NE(fresh, again);
  deallocate_huge(fresh, bytes);
  deallocate_huge(again, 4 * kHugePage - 1);
  deallocate_huge(other, 6 * kHugePage);
#endif
}

TEST(HugePages, BlocksTakenAndFreedOnManyThreadsAreNeverShared) {
  tbb::parallel_for(0, 256, [](int task) {
    // Sizes from 256 KiB to 8 MiB, several tasks per size, so kept blocks change hands.
    const size_t n = (kHugeThreshold / 4) << (task % 6);
    HugeVector<uint32_t> v(n);
    for (size_t i = 0; i < n; i += 1024) v[i] = uint32_t(task);
    for (size_t i = 0; i < n; i += 1024) ASSERT_EQ(v[i], uint32_t(task)) << "task " << task;
  });
}

}  // namespace
}  // namespace vsd
