#include "vsd/frame.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "vsd/error.hpp"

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
  polygons.clear();
  stats = Stats();
}

void PolygonList::add(int32_t face_id, std::span<const glm::dvec2> corners,
                      std::span<const float> corner_depth) {
  if (corner_depth.size() != corners.size()) {
    throw Error("PolygonList::add: " + std::to_string(corners.size()) + " corners but " +
                std::to_string(corner_depth.size()) + " depths");
  }
  face.push_back(face_id);
  points.insert(points.end(), corners.begin(), corners.end());
  depth.insert(depth.end(), corner_depth.begin(), corner_depth.end());
  offsets.push_back(static_cast<uint32_t>(points.size()));
}

void PolygonList::clear() {
  face.clear();
  offsets.assign(1, 0);
  points.clear();
  depth.clear();
}

}  // namespace vsd
