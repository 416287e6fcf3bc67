#include <algorithm>
#include <limits>

#include "vsd/frame.hpp"

namespace vsd {

void Stats::set(const std::string& name, double value) {
  for (auto& [n, v] : entries_) {
    if (n == name) {
      v = value;
      return;
    }
  }
  entries_.emplace_back(name, value);
}

void Stats::add(const std::string& name, double value) { set(name, get(name) + value); }

double Stats::get(const std::string& name) const {
  for (const auto& [n, v] : entries_) {
    if (n == name) return v;
  }
  return 0.0;
}

bool Stats::has(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == name; });
}

Frame::Frame(int w, int h)
    : width(w),
      height(h),
      face(static_cast<size_t>(w) * h, -1),
      depth(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity()) {}

void Frame::reshape(int w, int h) {
  width = w;
  height = h;
  const size_t n = static_cast<size_t>(w) * h;
  face.resize(n);
  depth.resize(n);
  color.clear();
  stats = Stats();
}

}  // namespace vsd
