// Frame: what every algorithm writes for a view. Per pixel, row-major, row 0 at the top:
//  face  — the visible face id, -1 for background;
//  depth — view-axis depth of the visible surface at the pixel centre, +inf for background.
// Statistics are named counters in the order the algorithm reports them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vsd {

struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 255;
};

class Stats {
 public:
  void set(const std::string& name, double value);
  void add(const std::string& name, double value);
  double get(const std::string& name) const;  // 0 if absent
  bool has(const std::string& name) const;
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

struct Frame {
  int width = 0, height = 0;
  std::vector<int32_t> face;
  std::vector<float> depth;
  std::vector<Rgba8> color;  // filled by shading (vsd::shade) unless the algorithm resolves colour
  Stats stats;

  Frame() = default;
  Frame(int w, int h);  // background everywhere
  // Makes the frame w x h, keeping its storage when it already has room; contents are unspecified
  // (an algorithm that calls this writes every pixel) and the statistics are cleared.
  void reshape(int w, int h);
  size_t pixel(int x, int y) const { return static_cast<size_t>(y) * width + x; }
};

}  // namespace vsd
