// Reports the progress of a long parallel loop through RenderOptions::progress: counts finished
// steps from any thread and calls the callback serialised, at most every 0.1 s, and once at the
// end, so a caller can redraw a status line without locking of its own.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>

namespace vsd {

class ProgressReporter {
 public:
  ProgressReporter(const std::function<void(int, int)>& callback, int total)
      : callback_(callback), total_(total), last_(std::chrono::steady_clock::now()) {}

  // One more step is done.
  void step() {
    const int done = ++done_;
    if (!callback_) return;
    const bool last = done == total_;
    std::unique_lock lock(mutex_, std::defer_lock);
    if (last) {
      lock.lock();  // the final call is never skipped
    } else if (!lock.try_lock()) {
      return;
    }
    const auto now = std::chrono::steady_clock::now();
    if (!last && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    if (done > reported_) reported_ = done, callback_(done, total_);
  }

 private:
  const std::function<void(int, int)>& callback_;
  const int total_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
  int reported_ = 0;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace vsd
