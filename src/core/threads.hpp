// The worker count of a task_arena for RenderOptions::threads.
#pragma once

#include <algorithm>
#include <memory>

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace vsd {

// Every core for 0; else `threads`, but no more than TBB runs at once: asking for more changes
// nothing (results never depend on the thread count) but makes TBB print a warning.
inline int arena_threads(int threads) {
  return threads > 0 ? std::min(threads, tbb::info::default_concurrency())
                     : tbb::task_arena::automatic;
}

// The task arena a render runs in, kept from frame to frame while the thread count stays: a new
// one each frame cost about 30 us on two cores (a percent of a small frame), a kept one 1 us. One
// per algorithm, which renders one frame at a time.
class FrameArena {
 public:
  tbb::task_arena& operator()(int threads) {
    const int want = arena_threads(threads);
    if (!arena_ || want != threads_) {
      arena_ = std::make_unique<tbb::task_arena>(want);
      threads_ = want;
    }
    return *arena_;
  }

 private:
  std::unique_ptr<tbb::task_arena> arena_;
  int threads_ = 0;
};

}  // namespace vsd
