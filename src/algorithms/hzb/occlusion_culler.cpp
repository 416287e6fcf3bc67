// The occlusion-query API (vsd/occlusion.hpp): occluders drawn by the shared rasteriser into a
// depth buffer under a z-pyramid, queries tested against the pyramid and, where it cannot decide,
// against the buffer's samples.
//
// This work is based on: N. Greene, M. Kass, G. Miller, "Hierarchical Z-Buffer Visibility",
// SIGGRAPH 1993 (the pyramid and its tests), and J. Hasselgren, M. Andersson, T. Akenine-Möller,
// "Masked Software Occlusion Culling", HPG 2016 (the queries engines ask; the fast mode's masked
// buffer, raster/masked_depth).
//
// The two modes share everything but level 0 of the pyramid: kExact's is a reversed-Z key per
// pixel, written by the z-buffer's depth-only test; kFast's is the masked buffer's reference
// layer, one key per 8 x 4 pixels. A rectangle is tested by ZPyramid::hidden over its cells; a
// box by its screen rectangle (raster/screen_box), then, in kExact where that is not enough, by
// its faces' samples; triangles by their samples, each compared with its cell of level 0.
#include "vsd/occlusion.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/backface.hpp"
#include "core/finite.hpp"
#include "core/float_step.hpp"
#include "core/threads.hpp"
#include "explain/pictures.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/masked_depth.hpp"
#include "raster/rasterizer.hpp"
#include "raster/resolve_simd.hpp"
#include "raster/scan.hpp"
#include "raster/screen_box.hpp"
#include "raster/triangle_setup.hpp"
#include "raster/z_pyramid.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

constexpr float kClear = -std::numeric_limits<float>::infinity();
// Occluders are binned in 64 x 64 tiles: level 6 of an exact pyramid, 8 x 16 masked cells.
constexpr int kTileLog = 6, kTileSize = 1 << kTileLog;

// What a query counted, added to the culler's totals once per call.
struct QueryCounts {
  uint64_t queries = 0, visible = 0, occluded = 0, view_culled = 0, rasterized = 0, samples = 0;
  Occlusion answer(Occlusion o) {
    ++queries;
    visible += o == Occlusion::kVisible, occluded += o == Occlusion::kOccluded;
    view_culled += o == Occlusion::kViewCulled;
    return o;
  }
};

}  // namespace

const char* to_string(Occlusion o) {
  switch (o) {
    case Occlusion::kVisible:
      return "visible";
    case Occlusion::kOccluded:
      return "occluded";
    case Occlusion::kViewCulled:
      return "view-culled";
  }
  return "?";
}

struct OcclusionCuller::Impl {
  View view;
  OcclusionMode mode;
  int threads;
  Viewport vp;
  glm::dmat4 mvp;
  FacingTest faces;                    // winding, and which of a box's faces face the eye
  int cell_w_log = 0, cell_h_log = 0;  // level 0's cells, in pixels (log 2)
  std::vector<float> depth;            // kExact: a key per pixel
  MaskedDepth masked;                  // kFast
  ZPyramid pyramid;
  Rasterizer raster;
  ArenaCache arena;
  OcclusionStats drawn;  // the occluders' counts
  std::atomic<uint64_t> queries{0}, visible{0}, occluded{0}, view_culled{0}, rasterized{0},
      samples{0};
  std::vector<glm::vec3> world;  // render_occluders' positions times its model
  std::vector<uint32_t> order;   // the occluders kept by their winding
  std::vector<DepthTestCounts> depth_counts;
  std::vector<MaskedDepth::Counts> masked_counts;

  Impl(const View& v, OcclusionMode m, int t)
      : view((validate(v), v)),
        mode(m),
        threads(t),
        vp(v, true),
        mvp(view_projection(v)),
        faces(v.camera) {
    if (t < 0) throw Error("occlusion culler: thread count " + std::to_string(t) + " < 0");
    if (mode == OcclusionMode::kFast) {
      cell_w_log = MaskedDepth::kCellWidthLog, cell_h_log = MaskedDepth::kCellHeightLog;
    }
    clear();
  }

  void clear() {
    if (mode == OcclusionMode::kExact) {
      depth.assign(size_t(view.width) * size_t(view.height), kClear);
      pyramid.reset(depth.data(), view.width, view.height);
    } else {
      masked.reset(view.width, view.height);
      // The pyramid's level 0 is the padded rows; the cells past the picture stay clear.
      pyramid.reset(masked.reference(), masked.stride(), masked.cells_y());
    }
    drawn = {};
    for (auto* c : {&queries, &visible, &occluded, &view_culled, &rasterized, &samples})
      c->store(0, std::memory_order_relaxed);
  }

  void add(const QueryCounts& c) {
    queries.fetch_add(c.queries, std::memory_order_relaxed);
    visible.fetch_add(c.visible, std::memory_order_relaxed);
    occluded.fetch_add(c.occluded, std::memory_order_relaxed);
    view_culled.fetch_add(c.view_culled, std::memory_order_relaxed);
    rasterized.fetch_add(c.rasterized, std::memory_order_relaxed);
    samples.fetch_add(c.samples, std::memory_order_relaxed);
  }

  // The key level 0 holds over pixel (x, y).
  float stored(int x, int y) const {
    return mode == OcclusionMode::kExact ? depth[size_t(y) * size_t(view.width) + size_t(x)]
                                         : masked.reference(x >> MaskedDepth::kCellWidthLog,
                                                            y >> MaskedDepth::kCellHeightLog);
  }

  // Whether everything at key `key` or farther is hidden over the pixels [x0, x1] x [y0, y1]
  // (inclusive, within the picture).
  bool rect_hidden(int x0, int y0, int x1, int y1, float key) const {
    return pyramid.hidden(x0 >> cell_w_log, y0 >> cell_h_log, x1 >> cell_w_log, y1 >> cell_h_log,
                          key);
  }

  // The triangles indices[3i ..] of `positions` (times `model`): checked, and in world space.
  std::span<const glm::vec3> world_positions(const char* call, std::span<const glm::vec3> positions,
                                             std::span<const uint32_t> indices,
                                             const glm::dmat4& model,
                                             std::vector<glm::vec3>& out) const {
    const std::string where = std::string(call) + ": ";
    if (indices.size() % 3 != 0) {
      throw Error(where + std::to_string(indices.size()) + " indices, not a multiple of 3");
    }
    // The largest index first, in a loop without exits (the compiler's vectors), then the
    // first bad one if there is one.
    uint32_t largest = 0;
    for (const uint32_t i : indices) largest = std::max(largest, i);
    for (size_t i = 0; largest >= positions.size() && i < indices.size(); ++i) {
      if (indices[i] >= positions.size()) {
        throw Error(where + "index " + std::to_string(i) + " (triangle " + std::to_string(i / 3) +
                    ") is " + std::to_string(indices[i]) + ", past the " +
                    std::to_string(positions.size()) + " positions");
      }
    }
    if (!finite(model)) throw Error(where + "the model matrix is not finite");
    bool all_finite = true;  // likewise
    for (const glm::vec3& p : positions) all_finite &= finite(p);
    for (size_t i = 0; !all_finite && i < positions.size(); ++i) {
      if (!finite(positions[i])) {
        throw Error(where + "position " + std::to_string(i) + " is not finite");
      }
    }
    const bool identity = model == glm::dmat4(1.0);
    if (identity) return positions;
    out.resize(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
      out[i] = glm::vec3(model * glm::dvec4(positions[i], 1.0));
      if (!finite(out[i])) {
        throw Error(where + "position " + std::to_string(i) + " times the model is not finite");
      }
    }
    return out;
  }

  // Whether triangle t of `indices` counts under `cull`.
  bool kept(std::span<const glm::vec3> pos, std::span<const uint32_t> indices, size_t t,
            CullMode cull) const {
    if (cull == CullMode::kNone) return true;
    const glm::dvec3 a = pos[indices[3 * t]], b = pos[indices[3 * t + 1]],
                     c = pos[indices[3 * t + 2]];
    const Facing f = faces(glm::cross(b - a, c - a), a);
    return f != (cull == CullMode::kBack ? Facing::kBack : Facing::kFront);
  }

  void render(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
              CullMode cull, const glm::dmat4& model) {
    const std::span<const glm::vec3> pos =
        world_positions("render_occluders", positions, indices, model, world);
    const size_t triangles = indices.size() / 3;
    // Without culling, every triangle in index order (an empty order).
    order.clear();
    if (cull != CullMode::kNone) {
      for (size_t t = 0; t < triangles; ++t) {
        if (kept(pos, indices, t, cull)) order.push_back(uint32_t(t));
      }
    }
    const size_t kept_triangles = cull == CullMode::kNone ? triangles : order.size();
    drawn.occluder_triangles += triangles;
    drawn.occluder_triangles_culled += triangles - kept_triangles;
    if (kept_triangles == 0) return;
    RasterInput input;
    input.positions = pos;
    input.corners = indices;
    input.order = order;
    const int w = view.width;
    arena(threads).execute([&] {
      raster.setup(view, input, kTileSize, kTileSize, true);
      if (mode == OcclusionMode::kExact) {
        depth_counts.assign(size_t(raster.tiles()), DepthTestCounts{});
        const DepthBuffers<float> b{depth.data(), nullptr, nullptr, 0, 0, w, depth.size()};
        draw_tiles(raster, pyramid, 0, 0, kTileLog, [&](int tile, const TileRect& r) {
          depth_only_test_tile_simd(true, raster, tile, r, b, depth_counts[size_t(tile)]);
        });
      } else {
        masked_counts.assign(size_t(raster.tiles()), MaskedDepth::Counts{});
        // A tile's 8 x 16 cells: levels 1 to 3 are its own.
        draw_tiles(raster, pyramid, cell_w_log, cell_h_log, 3, [&](int tile, const TileRect& r) {
          masked.draw_tile(raster, tile, r, masked_counts[size_t(tile)]);
        });
      }
    });
    const SetupCounts& s = raster.counts();
    drawn.occluder_triangles_rejected += s.rejected;
    drawn.occluder_triangles_clipped += s.clipped;
    drawn.occluder_triangles_rasterized += s.rasterized;
    for (const DepthTestCounts& c : depth_counts) drawn.occluder_fragments += c.tested;
    for (const MaskedDepth::Counts& c : masked_counts) {
      drawn.occluder_fragments += c.updates, drawn.occluder_triangles_skipped += c.skipped;
    }
    depth_counts.clear(), masked_counts.clear();
  }

  Occlusion rect(double x0, double y0, double x1, double y1, double nearest,
                 QueryCounts& counts) const {
    if (std::isnan(x0) || std::isnan(y0) || std::isnan(x1) || std::isnan(y1)) {
      throw Error("test_rect: a coordinate is NaN");
    }
    if (std::isnan(nearest)) throw Error("test_rect: the nearest depth is NaN");
    // The pixels whose centres x + 0.5 lie in [x0, x1], within the picture.
    const double w = view.width, h = view.height;
    const double px0 = std::max(0.0, std::ceil(x0 - 0.5)),
                 px1 = std::min(w - 1, std::floor(x1 - 0.5));
    const double py0 = std::max(0.0, std::ceil(y0 - 0.5)),
                 py1 = std::min(h - 1, std::floor(y1 - 0.5));
    if (px0 > px1 || py0 > py1 || nearest > vp.far) return counts.answer(Occlusion::kViewCulled);
    if (!(nearest > vp.near)) return counts.answer(Occlusion::kVisible);
    // Rounded up a step: an occluder's key is rounded to nearest, and one as near is no cover.
    const float key = next_up(float_up(vp.depth_key(nearest)));
    return counts.answer(rect_hidden(int(px0), int(py0), int(px1), int(py1), key)
                             ? Occlusion::kOccluded
                             : Occlusion::kVisible);
  }

  // The samples of one world-space triangle against the buffer: whether it covers any, and
  // whether any is as near as what is stored there or nearer.
  struct Samples {
    bool covered = false, visible = false;
    Occlusion answer() const {
      return visible   ? Occlusion::kVisible
             : covered ? Occlusion::kOccluded
                       : Occlusion::kViewCulled;
    }
  };
  void triangle_samples(const glm::vec3 (&corner)[3], Samples& out, QueryCounts& counts) const {
    glm::dvec4 clip[3];
    for (int k = 0; k < 3; ++k) {
      uint8_t code;
      ScreenVertex screen;
      project_vertex(vp, mvp, corner[k], clip[k], code, screen);
    }
    thread_local RasterTriangles tris;
    tris.clear();
    SetupCounts setup;
    setup_triangle(vp, clip, 0, tris, setup);
    for (const RasterTriangle& tri : tris) {
      for_each_span(tri, tri.ymin, tri.ymax + 1, [&](int y, int x0, int x1) {
        out.covered = true;
        if (out.visible) return;
        for (int x = x0; x <= x1; ++x) {
          ++counts.samples;
          // The key the z-buffer's depth test computes (raster/depth_test.hpp).
          if (float(tri.z_at(x, y)) >= stored(x, y)) {
            out.visible = true;
            return;
          }
        }
      });
      if (out.visible) return;
    }
  }

  // What the screen rectangle of world box [lo, hi] settles (`decided`): outside the view
  // volume, kViewCulled; hidden, kOccluded; across the near plane, kVisible if `near_visible`.
  Occlusion box_rect(const glm::vec3& lo, const glm::vec3& hi, bool near_visible,
                     bool& decided) const {
    const ScreenBox b = screen_box(lo, hi, vp, mvp, view.width, view.height);
    decided = true;
    if (b.kind == ScreenBox::kOutside) return Occlusion::kViewCulled;
    if (b.kind == ScreenBox::kAcrossNear) {
      decided = near_visible;
      return Occlusion::kVisible;
    }
    const int x0 = std::max(b.x0, 0), y0 = std::max(b.y0, 0);
    const int x1 = std::min(b.x1, view.width - 1), y1 = std::min(b.y1, view.height - 1);
    if (rect_hidden(x0, y0, x1, y1, b.key)) return Occlusion::kOccluded;
    decided = false;
    return Occlusion::kVisible;
  }

  Occlusion box(const Bounds& box, QueryCounts& counts) const {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(box.min[k]) || std::isnan(box.max[k])) {
        throw Error("test_box: a coordinate of the box is NaN");
      }
    }
    if (box.min.x > box.max.x || box.min.y > box.max.y || box.min.z > box.max.z) {
      return counts.answer(Occlusion::kViewCulled);
    }
    // The box the rasteriser would draw: its corners rounded to float as every position is. One
    // reaching past what a float holds cannot be projected, so it cannot be culled.
    const glm::vec3 lo(box.min), hi(box.max);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(lo[k]) || !std::isfinite(hi[k])) return counts.answer(Occlusion::kVisible);
    }
    bool decided = false;
    const Occlusion o = box_rect(lo, hi, true, decided);
    if (decided || mode == OcclusionMode::kFast) return counts.answer(o);
    // Its faces that face the eye (the others lie behind them), two triangles each.
    ++counts.rasterized;
    Samples s;
    const glm::vec3 c[2] = {lo, hi};
    for (int axis = 0; axis < 3 && !s.visible; ++axis) {
      for (int side = 0; side < 2 && !s.visible; ++side) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        glm::vec3 q[4];
        for (int k = 0; k < 4; ++k) {
          q[k][axis] = c[side][axis];
          q[k][u] = c[k == 1 || k == 2][u];
          q[k][v] = c[k >= 2][v];
        }
        // Face `side` of `axis`: its outward normal along -axis or +axis.
        glm::dvec3 normal(0.0);
        normal[axis] = side ? 1.0 : -1.0;
        if (faces(normal, q[0]) != Facing::kFront) continue;
        const glm::vec3 t0[3] = {q[0], q[1], q[2]}, t1[3] = {q[0], q[2], q[3]};
        triangle_samples(t0, s, counts);
        if (!s.visible) triangle_samples(t1, s, counts);
      }
    }
    return counts.answer(s.answer());
  }

  Occlusion triangles(std::span<const glm::vec3> positions, std::span<const uint32_t> indices,
                      CullMode cull, const glm::dmat4& model, QueryCounts& counts) const {
    thread_local std::vector<glm::vec3> moved;
    const std::span<const glm::vec3> pos =
        world_positions("test_triangles", positions, indices, model, moved);
    // First the box around them, which may settle it; across the near plane they are clipped
    // as the z-buffer clips them.
    Bounds bounds;
    for (const uint32_t i : indices) bounds.add(glm::dvec3(pos[i]));
    if (bounds.empty()) return counts.answer(Occlusion::kViewCulled);
    bool decided = false;
    const Occlusion o = box_rect(glm::vec3(bounds.min), glm::vec3(bounds.max), false, decided);
    if (decided) return counts.answer(o);
    ++counts.rasterized;
    Samples s;
    for (size_t t = 0; t < indices.size() / 3 && !s.visible; ++t) {
      if (!kept(pos, indices, t, cull)) continue;
      const glm::vec3 corner[3] = {pos[indices[3 * t]], pos[indices[3 * t + 1]],
                                   pos[indices[3 * t + 2]]};
      triangle_samples(corner, s, counts);
    }
    return counts.answer(s.answer());
  }
};

OcclusionCuller::OcclusionCuller(const View& view, OcclusionMode mode, int threads)
    : impl_(std::make_unique<Impl>(view, mode, threads)) {}
OcclusionCuller::~OcclusionCuller() = default;
OcclusionCuller::OcclusionCuller(OcclusionCuller&&) noexcept = default;
OcclusionCuller& OcclusionCuller::operator=(OcclusionCuller&&) noexcept = default;

const View& OcclusionCuller::view() const { return impl_->view; }
OcclusionMode OcclusionCuller::mode() const { return impl_->mode; }
void OcclusionCuller::clear() { impl_->clear(); }
void OcclusionCuller::set_view(const View& view) {
  impl_ = std::make_unique<Impl>(view, impl_->mode, impl_->threads);
}

void OcclusionCuller::render_occluders(std::span<const glm::vec3> positions,
                                       std::span<const uint32_t> indices, CullMode cull,
                                       const glm::dmat4& model) {
  impl_->render(positions, indices, cull, model);
}

Occlusion OcclusionCuller::test_rect(double x0, double y0, double x1, double y1,
                                     double nearest) const {
  QueryCounts c;
  const Occlusion o = impl_->rect(x0, y0, x1, y1, nearest, c);
  impl_->add(c);
  return o;
}

Occlusion OcclusionCuller::test_box(const Bounds& box) const {
  QueryCounts c;
  const Occlusion o = impl_->box(box, c);
  impl_->add(c);
  return o;
}

Occlusion OcclusionCuller::test_triangles(std::span<const glm::vec3> positions,
                                          std::span<const uint32_t> indices, CullMode cull,
                                          const glm::dmat4& model) const {
  QueryCounts c;
  const Occlusion o = impl_->triangles(positions, indices, cull, model, c);
  impl_->add(c);
  return o;
}

void OcclusionCuller::test_boxes(std::span<const Bounds> boxes, std::span<Occlusion> out) const {
  if (boxes.size() != out.size()) {
    throw Error("test_boxes: " + std::to_string(boxes.size()) + " boxes but " +
                std::to_string(out.size()) + " answers");
  }
  Impl& impl = *impl_;
  impl.arena(impl.threads).execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, boxes.size(), 256),
                      [&](const tbb::blocked_range<size_t>& range) {
                        QueryCounts c;
                        for (size_t i = range.begin(); i != range.end(); ++i)
                          out[i] = impl.box(boxes[i], c);
                        impl.add(c);
                      });
  });
}

std::vector<float> OcclusionCuller::depth() const {
  const Impl& impl = *impl_;
  const int w = impl.view.width, h = impl.view.height;
  const size_t n = size_t(w) * size_t(h);
  // The key over each pixel: kExact's buffer itself, kFast's cells spread over their pixels.
  std::vector<float> keys;
  if (impl.mode == OcclusionMode::kFast) {
    keys.resize(n);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) keys[size_t(y) * size_t(w) + size_t(x)] = impl.stored(x, y);
    }
  }
  std::vector<float> out(n);
  depth_of_keys_simd(impl.vp, keys.empty() ? impl.depth.data() : keys.data(), kClear, n,
                     out.data());
  return out;
}

void OcclusionCuller::write_depth_png(const std::string& path) const {
  const std::vector<float> d = depth();
  const std::vector<double> values(d.begin(), d.end());
  const bool exact = impl_->mode == OcclusionMode::kExact;
  write_png(path, gray_picture(impl_->view.width, impl_->view.height, values,
                               {exact ? "occlusion buffer (exact): the occluders' depth per pixel, "
                                        "near = white"
                                      : "occlusion buffer (fast): each 8 x 4 cell's reference "
                                        "depth, the farthest its occluders may be; near = white",
                                "view-axis depth", "no occluder drawn"}));
}

OcclusionStats OcclusionCuller::stats() const {
  const Impl& impl = *impl_;
  OcclusionStats s = impl.drawn;
  s.queries = impl.queries.load(std::memory_order_relaxed);
  s.visible = impl.visible.load(std::memory_order_relaxed);
  s.occluded = impl.occluded.load(std::memory_order_relaxed);
  s.view_culled = impl.view_culled.load(std::memory_order_relaxed);
  s.queries_rasterized = impl.rasterized.load(std::memory_order_relaxed);
  s.samples_tested = impl.samples.load(std::memory_order_relaxed);
  return s;
}

}  // namespace vsd
