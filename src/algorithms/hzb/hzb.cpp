// The hierarchical z-buffer.
// This work is based on: N. Greene, M. Kass, G. Miller, "Hierarchical Z-Buffer Visibility",
// SIGGRAPH 1993 — an object-space hierarchy walked front to back, each node's box tested against
// a z-pyramid of the depth drawn so far (raster/z_pyramid), so one look-up culls a whole hidden
// subtree before any of it is set up or rasterised (lecture notes 001 and 003).
//
// The hierarchy is the shared BVH over the scene's triangles (src/bvh), not an octree: its boxes
// are tight around the triangles they hold (an octree's cells are not, and a triangle over
// several cells is either split or referred to from each) and it is built in parallel, about
// 0.2 s per million triangles. It is walked collapsed to 8-wide nodes (bvh/wide_bvh): a node's
// eight child boxes lie side by side in four cache lines, each tested at its parent (a culled
// child is never read), the open ones visited nearest first.
//
// Per frame:
//  1. nothing is projected up front: each batch projects the vertices it is the first to use
//     (Rasterizer::project_used), so most of a big scene's vertices are never looked at;
//  2. the tree is walked front to back; a node whose box is outside the picture is culled by the
//     view, one whose box lies wholly behind the depth already drawn over its screen rectangle
//     (ZPyramid::occluded, with the box's nearest depth) is culled with its whole subtree; the
//     triangles of the leaves reached are gathered into batches, and each batch is rasterised,
//     depth alone, into the frame's depth buffer, whose pyramid is then brought up to date over
//     the tiles it drew into (batches grow as the walk goes on: the first, nearest, ones make the
//     occluders that cull the most);
//  3. each pixel's winner is resolved (Rasterizer::resolve). The batches' depth test keeps, of
//     equal depths, the lowest primitive index (depth_test_lowest_id_tile_simd), which is the one
//     the z-buffer keeps drawing in index order: the frame equals the z-buffer's bit for bit, ties
//     included, since everything culled is strictly farther than what was drawn over it.
#include "algorithms/hzb/hzb.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"
#include "core/bits.hpp"
#include "core/threads.hpp"
#include "explain/pictures.hpp"
#include "raster/depth_format.hpp"
#include "raster/depth_test.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/rasterizer.hpp"
#include "raster/screen_box.hpp"
#include "raster/triangle_input.hpp"
#include "raster/z_pyramid.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

// The batches are binned in 64 x 64 tiles, aligned with the pyramid's level 6, so each tile's
// levels 1 to 6 are updated on its own thread; the resolve goes in bands of 32 lines.
constexpr int kTileLog = 6, kTileSize = 1 << kTileLog, kBandHeight = 32;
// Triangles per batch: the first small, so the nearest occluders are in the pyramid early; then
// doubling, since each flush costs a set-up pass and a pyramid update.
constexpr size_t kFirstBatch = 512, kMaxBatch = 8192;

using Reversed = DepthTraits<DepthFormat::kReversedFloat32>;

class Hzb final : public Algorithm {
 public:
  Hzb() : Algorithm(hzb_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    scene_.build(scene, flatten(scene));
    const auto& tris = scene_.triangles.triangles;
    const auto& pos = scene_.triangles.flat.positions;
    bvh_ = bvh::build_bvh(tris.size(), [&](size_t i) {
      bvh::Box b;
      for (int k = 0; k < 3; ++k) b.grow(pos[tris[i][k]]);
      return b;
    });
    wide_ = bvh::collapse(bvh_);
    previous_.clear();
    // Triangles under each wide node (children come after their parent).
    under_.assign(wide_.nodes.size(), 0);
    for (size_t i = wide_.nodes.size(); i-- > 0;) {
      for (const uint32_t ref : wide_.nodes[i].child) under_[i] += under(ref);
    }
  }

  uint32_t under(uint32_t ref) const {
    return ref == bvh::kEmptyRef ? 0 : bvh::is_leaf(ref) ? bvh::leaf_count(ref) : under_[ref];
  }

  // previous_: every triangle that won a pixel of this frame, for the next one.
  void keep_winners() {
    const size_t words = drawn_.size();
    if (won_.size() != words) won_ = std::vector<std::atomic<uint64_t>>(words);
    for (auto& w : won_) w.store(0, std::memory_order_relaxed);
    const size_t pixels = winner_.size();
    tbb::parallel_for(size_t(0), pixels, size_t(1) << 15, [&](size_t begin) {
      const size_t end = std::min(pixels, begin + (size_t(1) << 15));
      int32_t last = -1;  // runs of one winner are common
      for (size_t i = begin; i < end; ++i) {
        const int32_t p = winner_[i];
        if (p < 0 || p == last) continue;
        last = p;
        won_[size_t(p) / 64].fetch_or(uint64_t(1) << (p % 64), std::memory_order_relaxed);
      }
    });
    previous_.clear();
    for (size_t k = 0; k < words; ++k) {
      for (uint64_t bits = won_[k].load(std::memory_order_relaxed); bits != 0; bits &= bits - 1) {
        previous_.push_back(uint32_t(k * 64 + size_t(std::countr_zero(bits))));
      }
    }
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const int w = view.width, h = view.height;
    frame.reshape(w, h);
    size_t culled = 0;
    std::vector<uint8_t> drawn;
    RasterInput input = scene_.culled_input(view.camera, options.cull, drawn, culled);
    tbb::task_arena& arena = arena_(options.threads);
    Counts counts;
    arena.execute([&] {
      raster_.project_none(input);
      culled_rects_.clear();
      walk(view, input, counts, !options.explain_dir.empty(), option(options, "coherence") == "on");
      // Step 3: each pixel's winner resolved, in bands of rows.
      const int bands = (h + kBandHeight - 1) / kBandHeight;
      band_covered_.assign(size_t(bands), 0);
      tbb::parallel_for(0, bands, [&](int band) {
        const TileRect r{0, band * kBandHeight, w, std::min(h, (band + 1) * kBandHeight)};
        band_covered_[size_t(band)] = raster_.resolve(
            view, scene_.planes, r, winner_.data() + frame.pixel(0, r.y0), size_t(w), frame);
      });
      keep_winners();
    });
    uint64_t covered = 0;
    for (const uint64_t c : band_covered_) covered += c;
    Stats& s = frame.stats;
    scene_.set_stats(s, culled, counts.setup);
    const double triangles = double(scene_.triangles.triangles.size());
    s.set("pixels_covered", double(covered));
    s.set("fragments_tested", double(counts.depth.tested));
    s.set("fragments_written", double(counts.depth.written));
    s.set("nodes_tested", double(counts.tested));
    s.set("nodes_culled_occluded", double(counts.occluded));
    s.set("nodes_culled_view", double(counts.outside));
    s.set("triangles_drawn", double(visible_.size()));
    s.set("triangles_culled_occluded", double(counts.triangles_occluded));
    s.set("triangles_culled_view", double(counts.triangles_outside));
    s.set("culled_share", triangles > 0 ? (triangles - double(visible_.size())) / triangles : 0.0);
    s.set("batches", double(counts.batches));
    s.set("triangles_from_previous_frame", double(counts.from_previous));
    if (!options.explain_dir.empty()) explain(options.explain_dir, view);
  }

  // culled.png: how many boxes were culled as hidden over each pixel (where the pyramid saved
  // work); pyramid.png: the pyramid's level 4, the farthest depth over each 16 x 16 pixels.
  void explain(const std::string& dir, const View& view) const {
    make_explain_folder(dir);
    const int w = view.width, h = view.height;
    std::vector<uint32_t> culled(size_t(w) * size_t(h), 0);
    uint32_t most = 0;
    for (const TileRect& r : culled_rects_) {
      for (int y = std::max(r.y0, 0); y <= std::min(r.y1, h - 1); ++y) {
        for (int x = std::max(r.x0, 0); x <= std::min(r.x1, w - 1); ++x) {
          most = std::max(most, ++culled[size_t(y) * size_t(w) + size_t(x)]);
        }
      }
    }
    write_png(dir + "/culled.png",
              heatmap_picture(w, h, culled, most,
                              {"hierarchical z-buffer: boxes culled as hidden over each pixel",
                               "boxes culled (whole subtrees, before any of them was set up)",
                               "0: no box culled there"}));
    const int level = std::min(4, pyramid_.levels());
    std::vector<double> farthest(culled.size());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float key = pyramid_.at(level, x >> level, y >> level);
        farthest[size_t(y) * size_t(w) + size_t(x)] =
            std::isfinite(key) ? double(key) : std::numeric_limits<double>::infinity();
      }
    }
    write_png(dir + "/pyramid.png",
              gray_picture(w, h, farthest,
                           {"z-pyramid level " + std::to_string(level) +
                                ": the farthest depth drawn over each cell, near = white",
                            "1 - window z (reversed-Z)",
                            "a pixel of the cell still clear: it hides nothing"},
                           {false, true}));
  }

  struct Counts {
    DepthTestCounts depth;  // fragments, over the batches
    SetupCounts setup;      // the set-up's, over the batches
    uint64_t tested = 0, occluded = 0, outside = 0, batches = 0, from_previous = 0;
    uint64_t triangles_occluded = 0, triangles_outside = 0;
  };

  // Step 2: the walk, front to back, with its batches drawn as it goes.
  // With `keep_culled`, the screen rectangles of the boxes culled as hidden go to culled_rects_.
  // With `coherent`, the triangles that won a pixel in the last frame are drawn first, as one
  // batch, before anything is tested: from one frame to the next of a moving view most of them
  // are still in front, and the walk then starts with most of the occluders in the pyramid.
  void walk(const View& view, const RasterInput& input, Counts& counts, bool keep_culled,
            bool coherent) {
    const int w = view.width, h = view.height;
    depth_.assign(size_t(w) * size_t(h), Reversed::kClear);
    winner_.assign(depth_.size(), -1);
    pyramid_.reset(depth_.data(), w, h);
    visible_.clear();
    drawn_.assign(bit_words(scene_.triangles.triangles.size()), 0);
    if (wide_.nodes.empty()) return;
    if (coherent && !previous_.empty()) {
      for (const uint32_t t : previous_) insert_bit(drawn_, t);
      visible_ = previous_;
      counts.from_previous = previous_.size();
      draw_batch(view, input, 0, counts);
    }
    const Viewport vp(view, true);
    const glm::dmat4 mvp = view_projection(view);
    size_t batch_begin = visible_.size(), batch_limit = kFirstBatch;
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      const bvh::WideNode& node = wide_.nodes[stack.back()];
      stack.pop_back();
      // Each child's box tested here, at its parent (a culled child is never read); the inner
      // children left are visited nearest first.
      struct Open {
        double near;
        uint32_t node;
      } open[bvh::kWidth];
      int opened = 0;
      for (int i = 0; i < bvh::kWidth; ++i) {
        const uint32_t ref = node.child[i];
        if (ref == bvh::kEmptyRef) continue;
        ++counts.tested;
        const ScreenBox b =
            screen_box({node.box[0][i], node.box[1][i], node.box[2][i]},
                       {node.box[3][i], node.box[4][i], node.box[5][i]}, vp, mvp, w, h);
        if (b.kind == ScreenBox::kOutside) {
          ++counts.outside, counts.triangles_outside += under(ref);
          continue;
        }
        if (b.kind == ScreenBox::kOnScreen && pyramid_.occluded(b.x0, b.y0, b.x1, b.y1, b.key)) {
          ++counts.occluded, counts.triangles_occluded += under(ref);
          if (keep_culled) culled_rects_.push_back({b.x0, b.y0, b.x1, b.y1});
          continue;
        }
        if (!bvh::is_leaf(ref)) {
          open[opened++] = {b.near, ref};
          continue;
        }
        const uint32_t first = bvh::leaf_first(ref);
        for (uint32_t k = 0; k < bvh::leaf_count(ref); ++k) {
          const uint32_t t = bvh_.order[first + k];
          if (insert_bit(drawn_, t)) visible_.push_back(t);  // not drawn first already
        }
        if (visible_.size() - batch_begin >= batch_limit) {
          draw_batch(view, input, batch_begin, counts);
          batch_begin = visible_.size();
          batch_limit = std::min(kMaxBatch, 2 * batch_limit);
        }
      }
      // Farthest pushed first, so the nearest is walked next (an insertion sort of at most 8).
      for (int k = 1; k < opened; ++k) {
        for (int j = k; j > 0 && open[j - 1].near < open[j].near; --j)
          std::swap(open[j - 1], open[j]);
      }
      for (int k = 0; k < opened; ++k) stack.push_back(open[k].node);
    }
    if (visible_.size() > batch_begin) draw_batch(view, input, batch_begin, counts);
  }

  // Rasterises visible_[begin..] into depth_ and winner_ and updates the pyramid over the tiles
  // drawn into.
  void draw_batch(const View& view, const RasterInput& input, size_t begin, Counts& counts) {
    ++counts.batches;
    RasterInput batch = input;
    batch.order = std::span<const uint32_t>(visible_).subspan(begin);
    raster_.project_used(view, batch, true);
    raster_.setup_primitives(view, batch, kTileSize, kTileSize, true);
    counts.setup += raster_.counts();
    const int w = view.width;
    const size_t pixels = depth_.size();
    tile_counts_.assign(size_t(raster_.tiles()), DepthTestCounts{});
    draw_tiles(raster_, pyramid_, 0, 0, kTileLog, [&](int tile, const TileRect& r) {
      const DepthBuffers<float> b{depth_.data(), winner_.data(), nullptr, 0, 0, w, pixels};
      depth_test_lowest_id_tile_simd(raster_, tile, r, b, tile_counts_[size_t(tile)]);
    });
    for (const DepthTestCounts& c : tile_counts_) {
      counts.depth.tested += c.tested, counts.depth.written += c.written;
    }
  }

  RasterScene scene_;
  bvh::Bvh bvh_;                 // its leaf order maps leaves to triangles
  bvh::WideBvh wide_;            // the tree walked
  std::vector<uint32_t> under_;  // triangles under each wide node
  Rasterizer raster_;
  std::vector<float> depth_;     // the walk's depth buffer, the pyramid's level 0
  std::vector<int32_t> winner_;  // each pixel's nearest primitive (the lowest of equals)
  ZPyramid pyramid_;
  std::vector<uint32_t> visible_;             // triangles drawn, in the walk's order
  std::vector<uint64_t> drawn_;               // a bit per triangle: in visible_
  std::vector<uint32_t> previous_;            // the last frame's winners, in index order
  std::vector<std::atomic<uint64_t>> won_;    // a bit per triangle, for previous_
  std::vector<DepthTestCounts> tile_counts_;  // per tile of a batch
  std::vector<uint64_t> band_covered_;        // per band of the resolve
  std::vector<TileRect> culled_rects_;        // for the explain pictures (inclusive)
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& hzb_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"hzb",
                    "hierarchical z-buffer: a BVH walked front to back, its boxes tested against a "
                    "z-pyramid, what survives rasterised (Greene, Kass, Miller 1993)",
                    {}};
    i.capabilities.depth_formats = {DepthFormat::kReversedFloat32};
    // The frame's 12, the walk's depth and winner buffers 8, the pyramid's levels 4/3 more.
    i.capabilities.bytes_per_pixel = 22;
    i.capabilities.options = {{"coherence",
                               "draw the triangles seen in the last frame first, then walk the "
                               "tree (temporal coherence; the frame is the same)",
                               {"on", "off"},
                               "on"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_hzb() { return std::make_unique<Hzb>(); }

}  // namespace vsd
