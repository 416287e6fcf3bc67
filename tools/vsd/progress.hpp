// Progress on a terminal: a single status line on stderr, redrawn in place, only when stderr is a
// terminal (quiet in pipes, logs and CI). The phase is kept either way, so running out of memory
// can say what was being done.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <new>
#include <string>

#include "vsd/error.hpp"

namespace vsd::cli {

class Progress {
 public:
  Progress() : enabled_(isatty(STDERR_FILENO) != 0) {}
  ~Progress() { done(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // "label" or "label k/n", with the time since the label first appeared (and, for k/n, an
  // estimate of the time left).
  void update(const std::string& label, int k = 0, int n = 0) {
    if (label != label_) label_ = label, start_ = std::chrono::steady_clock::now();
    if (!enabled_) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (n > 0 && k > 0 && k < n) {
      std::fprintf(stderr, "\r\033[Kvsd: %s %d/%d (%.1f s, about %.0f s left)", label.c_str(), k, n,
                   s, s * (n - k) / k);
    } else if (n > 0) {
      std::fprintf(stderr, "\r\033[Kvsd: %s %d/%d (%.1f s)", label.c_str(), k, n, s);
    } else {
      std::fprintf(stderr, "\r\033[Kvsd: %s…", label.c_str());
    }
    std::fflush(stderr);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r\033[K"), std::fflush(stderr);
    shown_ = false;
  }
  // Runs `work`; std::bad_alloc becomes vsd::Error("out of memory while <the phase>").
  template <class Work>
  void run(Work&& work) {
    try {
      work();
    } catch (const std::bad_alloc&) {
      done();
      throw Error("out of memory while " + (label_.empty() ? std::string("starting") : label_));
    }
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::string label_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace vsd::cli
