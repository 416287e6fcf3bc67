// The worker count of a task_arena for RenderOptions::threads.
#pragma once

#include <algorithm>
#include <map>
#include <mutex>

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace vsd {

// Every core for 0; else `threads`, but no more than TBB runs at once: asking for more changes
// nothing (results never depend on the thread count) but makes TBB print a warning.
inline int arena_threads(int threads) {
  return threads > 0 ? std::min(threads, tbb::info::default_concurrency())
                     : tbb::task_arena::automatic;
}

// Task arenas kept for the thread counts asked (RenderOptions::threads, SceneQuery's batches):
// making one each frame cost about 30 us on two cores (a percent of a small frame), reusing one
// 1 us. Safe to call from several threads at once; each arena lives as long as the cache.
class ArenaCache {
 public:
  tbb::task_arena& operator()(int threads) {
    const int n = arena_threads(threads);
    const std::lock_guard<std::mutex> lock(mutex_);
    return arenas_.try_emplace(n, n).first->second;
  }

 private:
  std::mutex mutex_;
  std::map<int, tbb::task_arena> arenas_;
};

}  // namespace vsd
