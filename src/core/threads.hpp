// The worker count of a task_arena for RenderOptions::threads.
#pragma once

#include <algorithm>

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace vsd {

// Every core for 0; else `threads`, but no more than TBB runs at once: asking for more changes
// nothing (results never depend on the thread count) but makes TBB print a warning.
inline int arena_threads(int threads) {
  return threads > 0 ? std::min(threads, tbb::info::default_concurrency())
                     : tbb::task_arena::automatic;
}

}  // namespace vsd
