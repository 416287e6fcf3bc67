// Occlusion queries as game engines call them for CPU occlusion culling: occluders are drawn into a
// depth buffer, then rectangles, boxes and triangles are tested against it. Modelled on Intel's
// Masked Occlusion Culling (J. Hasselgren, M. Andersson, T. Akenine-Möller, "Masked Software
// Occlusion Culling", HPG 2016): RenderTriangles, TestRect, TestTriangles and their answers; the
// depth is kept under a z-pyramid (Greene, Kass, Miller 1993), so a test reads a few cells, not
// every pixel. See docs/algorithms/occlusion.md.
//
// Conventions (DESIGN.md's pixels, depth and winding; vsd/camera.hpp):
//  - Occluders and queries are in world space (times `model`, where given), seen by the View of
//    the culler: pixels x right, y down, pixel (x, y) sampled at its centre (x + 0.5, y + 0.5).
//  - Occluders cover pixel centres by the rasteriser's fill rule (the top-left rule, vertices
//    snapped to 1/256 pixel) and are clipped to the view volume: the samples the z-buffer draws.
//  - A rectangle covers the pixels whose centres lie in [x0, x1] x [y0, y1] (pixel coordinates,
//    inclusive) and stands for something at view-axis depth `nearest` or farther.
//  - kOccluded: every sample the query covers is strictly behind what the occluders drew there.
//    kViewCulled: the query covers no sample (outside the view volume or the picture, or too thin
//    to cover a pixel centre). kVisible otherwise — also for a box crossing the near plane or
//    reaching past float range (infinite), a rectangle at or before the near plane, and a query
//    exactly as near as an occluder at a sample.
//    Triangles are clipped to the view volume as occluders are.
//  - Conservative, in both modes: never kOccluded for a query with a sample in front of every
//    occluder there. With kExact the answer is exact for the samples: test_triangles (and
//    test_box, whose faces are the triangles) says kOccluded exactly when the z-buffer, drawing
//    the query and then the occluders, would show no pixel of the query; test_rect, exactly when
//    every pixel centre of the rectangle holds an occluder nearer than `nearest`.
//  - kFast keeps, instead of a depth per pixel, a coverage mask and two depths per 8 x 4 pixels
//    (the paper's layers), each depth the farthest of what it stands for: a tenth of the memory
//    and writes, some kVisible answers for what is hidden (stats() counts none of them; the
//    occlusion benchmark reports the rate against kExact), never the reverse. Its test_box is the
//    box's screen rectangle, as engines test boxes.
//  - CullMode picks the occluder (or query) triangles that count by their winding as seen: kNone
//    (default) both sides, kBack drops the clockwise ones, kFront the counter-clockwise ones.
//
// Threads: render_occluders and test_boxes run on `threads` threads (0: every core); answers
// never depend on the count. The test_* methods are const and may be called from many threads
// at once, but not while render_occluders, clear or set_view runs.
//
// Errors (vsd::Error, naming the call and the element): an invalid view (vsd::validate); an index
// count not a multiple of three, an index past the positions, a non-finite position or model, a
// NaN rectangle coordinate, depth or box corner; test_boxes' spans of different sizes. An empty
// Bounds (min > max) is kViewCulled.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/camera.hpp"
#include "vsd/export.hpp"
#include "vsd/options.hpp"

namespace vsd {

enum class Occlusion : uint8_t { kVisible, kOccluded, kViewCulled };
VSD_API const char* to_string(Occlusion o);  // "visible", "occluded", "view-culled"

enum class OcclusionMode : uint8_t { kExact, kFast };

struct OcclusionStats {
  uint64_t occluder_triangles = 0;             // handed to render_occluders
  uint64_t occluder_triangles_culled = 0;      // dropped by their winding
  uint64_t occluder_triangles_rejected = 0;    // wholly outside the view volume
  uint64_t occluder_triangles_clipped = 0;     // crossing it, cut
  uint64_t occluder_triangles_rasterized = 0;  // after clipping, scan-converted
  uint64_t occluder_triangles_skipped = 0;     // kFast: behind the reference layer of every cell
  uint64_t occluder_fragments = 0;  // pixels written (kExact) or cell updates (kFast) tested
  uint64_t queries = 0;             // tests answered (each box of test_boxes one)
  uint64_t visible = 0, occluded = 0, view_culled = 0;
  uint64_t queries_rasterized = 0;  // answered by rasterising the query (not its rectangle alone)
  uint64_t samples_tested = 0;      // query pixels compared to the buffer
};

class VSD_API OcclusionCuller {
 public:
  explicit OcclusionCuller(const View& view, OcclusionMode mode = OcclusionMode::kExact,
                           int threads = 0);
  ~OcclusionCuller();
  OcclusionCuller(OcclusionCuller&&) noexcept;
  OcclusionCuller& operator=(OcclusionCuller&&) noexcept;

  const View& view() const;
  OcclusionMode mode() const;
  // A new frame: nothing drawn (and the statistics zeroed). set_view also takes a new view.
  void clear();
  void set_view(const View& view);

  // Draws the triangles indices[3i .. 3i + 3) of `positions` (times `model`) into the buffer.
  // Several calls add up; one big call is faster than many small ones (each costs a set-up pass).
  void render_occluders(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                        CullMode cull = CullMode::kNone, const glm::dmat4& model = glm::dmat4(1.0));

  Occlusion test_rect(double x0, double y0, double x1, double y1, double nearest) const;
  Occlusion test_box(const Bounds& box) const;
  Occlusion test_triangles(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                           CullMode cull = CullMode::kNone,
                           const glm::dmat4& model = glm::dmat4(1.0)) const;
  // test_box of every box, out[i] for boxes[i], in parallel.
  void test_boxes(std::span<const Bounds> boxes, std::span<Occlusion> out) const;

  // The buffer as view-axis depth per pixel, row-major, +inf where nothing was drawn (kFast: the
  // reference depth of the pixel's 8 x 4 cell, the farthest its occluders may be).
  std::vector<float> depth() const;
  // That depth as a grey picture (near white, nothing drawn dark blue) with a legend, as PNG.
  void write_depth_png(const std::string& path) const;

  OcclusionStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsd
