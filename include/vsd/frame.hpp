// Frame: what every algorithm writes for a view. Per pixel, row-major, row 0 at the top:
//  face  — the visible face id, -1 for background;
//  depth — view-axis depth of the visible surface at the pixel centre, +inf for background.
// Statistics are named counters in the order the algorithm reports them. Algorithms with vector
// output (Capabilities::vector_output) also list what they draw as polygons, in drawing order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/export.hpp"

namespace vsd {

struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 255;
};

class VSD_API Stats {
 public:
  void set(const std::string& name, double value);
  void add(const std::string& name, double value);
  double get(const std::string& name) const;  // 0 if absent
  bool has(const std::string& name) const;
  const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

// Polygons in drawing order: each is painted over the ones before it, so filling them in order
// gives the picture (an algorithm's display list: a face's projection or a fragment of it, split as
// the algorithm split it). Pixel coordinates, x to the right, y down, (0, 0) the image's top-left
// corner; polygon i has the corners [offsets[i], offsets[i + 1]) of `points`, with the view-axis
// depth of each corner in `depth`, and belongs to face[i]. Simple and planar in 3-D, convex or
// not, wound as the viewer sees them (counter-clockwise on the screen is a front face).
struct VSD_API PolygonList {
  std::vector<int32_t> face;
  std::vector<uint32_t> offsets{0};
  std::vector<glm::dvec2> points;
  std::vector<float> depth;

  size_t size() const { return face.size(); }
  std::span<const glm::dvec2> corners(size_t i) const {
    return {points.data() + offsets[i], points.data() + offsets[i + 1]};
  }
  // Appends a polygon; `corner_depth` has one depth per point.
  void add(int32_t face_id, std::span<const glm::dvec2> corners,
           std::span<const float> corner_depth);
  void clear();
};

struct VSD_API Frame {
  int width = 0, height = 0;
  std::vector<int32_t> face;
  std::vector<float> depth;
  std::vector<Rgba8> color;  // filled by shading (vsd::shade) unless the algorithm resolves colour
  PolygonList polygons;      // RenderOptions::vector_output: what is drawn, in drawing order
  Stats stats;

  Frame() = default;
  Frame(int w, int h);  // background everywhere
  // Makes the frame w x h, keeping its storage when it already has room; contents are unspecified
  // (an algorithm that calls this writes every pixel); colour, polygons and statistics are cleared.
  void reshape(int w, int h);
  size_t pixel(int x, int y) const { return static_cast<size_t>(y) * width + x; }
};

}  // namespace vsd
