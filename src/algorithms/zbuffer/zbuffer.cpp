// The z-buffer (depth buffer).
// This work is based on: E. Catmull, "A Subdivision Algorithm for Computer Display of Curved
// Surfaces", PhD thesis, University of Utah, 1974 (the depth buffer), with depth from the polygon's
// plane equation as the lecture notes describe it (z_{x+1} = z_x - A/C along a line, a constant
// step per line down the plane), here the same plane evaluated at each pixel, so that SIMD lanes
// compute it alike.
//
// Per frame: cull (core/backface), then the shared rasteriser (raster/rasterizer) clips, sets up
// and bins the scene's triangles, in scene order, into bands of scan lines or 2-D tiles (the
// option `bins`); the tiles are rasterised in parallel, each in scene order and in buffers of its
// own, so the frame never depends on the thread count. The float formats go through the SIMD
// depth test (raster/depth_test_simd), the fixed-point ones through the scalar loop it equals
// (raster/depth_test). After a tile is done, the rasteriser's resolve gives each pixel's winning
// triangle's face id and exact view-axis depth along the pixel-centre ray. With the option
// output=depth no winners are kept and the depth buffer itself becomes the frame's depth (a depth
// pre-pass, a shadow map, occluders).
#include "algorithms/zbuffer/zbuffer.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <type_traits>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/threads.hpp"
#include "explain/pictures.hpp"
#include "raster/depth_format.hpp"
#include "raster/depth_test.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/rasterizer.hpp"
#include "raster/triangle_input.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

// Bands of 32 scan lines (fewer triangles over two bands than with 16, and the band's buffers
// still in the cache: 400k random triangles 78 -> 67 ms), or 64 x 64 tiles.
constexpr int kBandHeight = 32, kTileSize = 64;

struct TileCounts {
  DepthTestCounts depth;
  uint64_t covered = 0;
  uint32_t max_tested = 0;
};

class ZBuffer final : public Algorithm {
 public:
  ZBuffer() : Algorithm(zbuffer_info()) {}

 private:
  void build_scene(const Scene& scene) override { scene_.build(scene, flatten(scene)); }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    switch (options.depth_format) {
      case DepthFormat::kFloat32:
        return render_as<DepthFormat::kFloat32>(view, options, frame, zbuf32_);
      case DepthFormat::kUnorm24:
        return render_as<DepthFormat::kUnorm24>(view, options, frame, zbuf32u_);
      case DepthFormat::kUnorm16:
        return render_as<DepthFormat::kUnorm16>(view, options, frame, zbuf32u_);
      case DepthFormat::kReversedFloat32:
        return render_as<DepthFormat::kReversedFloat32>(view, options, frame, zbuf32_);
    }
    throw Error("zbuffer: unknown depth format");
  }

  // Each tile is depth-tested in buffers of its own (TileDepthBuffers): the depth buffer, the
  // winning triangle's index per pixel (the resolve turns it into the face id) and, when asked,
  // the fragments tested per pixel. The whole picture's depth buffer and counts are kept only
  // for the explain pictures.

  template <DepthFormat F, class Stored>
  void render_as(const View& view, const RenderOptions& options, Frame& frame,
                 std::vector<Stored>& zbuf) {
    using Traits = DepthTraits<F>;
    const int w = view.width, h = view.height;
    const size_t pixels = size_t(w) * h;
    frame.reshape(w, h);
    const bool pictures = !options.explain_dir.empty();
    const bool count = options.pixel_counts || pictures;
    zbuf.resize(pictures ? pixels : 0);
    tested_.resize(pictures ? pixels : 0);
    size_t culled = 0;
    std::vector<uint8_t> drawn;
    const RasterInput input = scene_.culled_input(view.camera, options.cull, drawn, culled);
    const bool bands = option(options, "bins") == "bands";
    const bool depth_only = option(options, "output") == "depth";
    const Viewport viewport(view, Traits::kReversed);

    tbb::task_arena& arena = arena_(options.threads);
    Rasterizer& raster = raster_;
    std::vector<TileCounts> tile_counts;
    auto& stores = tile_stores<Stored>();
    arena.execute([&] {
      raster.setup(view, input, bands ? w : kTileSize, bands ? kBandHeight : kTileSize,
                   Traits::kReversed);
      tile_counts.assign(size_t(raster.tiles()), TileCounts{});
      tbb::parallel_for(0, raster.tiles(), [&](int tile) {
        const TileRect r = raster.tile(tile);
        const int tw = r.x1 - r.x0;
        TileCounts& counts = tile_counts[size_t(tile)];
        TileDepthBuffers<Stored>& store = stores.local();
        // The fixed-point formats' scalar test always writes winners.
        const bool winners = !depth_only || !std::is_same_v<Stored, float>;
        const DepthBuffers<Stored> b = store.reset(r, Traits::kClear, count, winners);
        if (depth_only) {
          if constexpr (std::is_same_v<Stored, float>) {
            depth_only_test_tile_simd(Traits::kReversed, raster, tile, r, b, counts.depth);
          } else if (raster.tile_triangles(tile) > 0) {
            depth_test_tile<Traits>(raster, tile, r, b, counts.depth);
          }
          counts.covered = resolve_depth_only<Traits>(viewport, r, b, frame);
        } else if constexpr (std::is_same_v<Stored, float>) {  // float32 and reversed-Z: SIMD
          // Winners by slot in a table of the tile's own, gathered before the resolve.
          counts.covered =
              depth_test_and_resolve_simd(Traits::kReversed, raster, tile, r, b, counts.depth,
                                          winner_tables_.local(), view, scene_.planes, frame);
        } else {
          if (raster.tile_triangles(tile) > 0)
            depth_test_tile<Traits>(raster, tile, r, b, counts.depth);
          counts.covered =
              raster.resolve(view, scene_.planes, r, store.winner.data(), size_t(tw), frame);
        }
        if (count && b.size)
          counts.max_tested = *std::max_element(store.tested.begin(), store.tested.end());
        if (!pictures) return;
        for (int y = r.y0; y < r.y1; ++y) {
          const size_t from = size_t(y - r.y0) * size_t(tw), to = frame.pixel(r.x0, y);
          std::copy_n(store.depth.begin() + std::ptrdiff_t(from), tw,
                      zbuf.begin() + std::ptrdiff_t(to));
          std::copy_n(store.tested.begin() + std::ptrdiff_t(from), tw,
                      tested_.begin() + std::ptrdiff_t(to));
        }
      });
    });

    TileCounts total;
    for (const TileCounts& c : tile_counts) {
      total.depth.tested += c.depth.tested, total.depth.written += c.depth.written;
      total.covered += c.covered;
      total.max_tested = std::max(total.max_tested, c.max_tested);
    }
    // Pixels some fragment was tested in: the same as the covered ones, since a fragment always
    // beats the clear; depth complexity is averaged over them.
    const SetupCounts& setup = raster.counts();
    Stats& s = frame.stats;
    scene_.set_stats(s, culled, setup);
    s.set("fragments_tested", double(total.depth.tested));
    s.set("fragments_written", double(total.depth.written));
    s.set("pixels_covered", double(total.covered));
    s.set("depth_complexity_mean",
          total.covered ? double(total.depth.tested) / double(total.covered) : 0.0);
    if (count) s.set("depth_complexity_max", double(total.max_tested));
    const double resolution = depth_resolution(F, view.camera);
    s.set("depth_resolution", resolution);
    s.set("depth_precision_low", resolution > kDepthResolutionLimit ? 1.0 : 0.0);
    if (!options.explain_dir.empty())
      explain(options.explain_dir, view, F, zbuf, tested_, total.max_tested);
  }

  template <class Stored>
  void explain(const std::string& dir, const View& view, DepthFormat format,
               const std::vector<Stored>& zbuf, const std::vector<uint32_t>& tested,
               uint32_t max_count) const {
    make_explain_folder(dir);
    std::vector<double> stored(zbuf.size());
    for (size_t i = 0; i < zbuf.size(); ++i) {
      stored[i] = tested[i] ? double(zbuf[i]) : std::numeric_limits<double>::infinity();
    }
    const bool reversed = format == DepthFormat::kReversedFloat32;
    const char* value = reversed                          ? "1 - window z"
                        : format == DepthFormat::kUnorm24 ? "round(window z x 16777215)"
                        : format == DepthFormat::kUnorm16 ? "round(window z x 65535)"
                                                          : "window z";
    const Caption depth{
        "z-buffer: stored window z (" + std::string(depth_format_name(format)) + "), near = white",
        std::string("stored value: ") + value, "background: buffer still clear"};
    write_png(dir + "/depth_buffer.png", gray_picture(view.width, view.height, stored, depth,
                                                      {std::is_integral_v<Stored>, reversed}));
    write_png(dir + "/overdraw.png",
              heatmap_picture(view.width, view.height, tested, max_count,
                              {"z-buffer: fragments tested per pixel (depth complexity)",
                               "fragments tested per pixel", "0: no fragment (background)"}));
  }

  template <class Stored>
  tbb::enumerable_thread_specific<TileDepthBuffers<Stored>>& tile_stores() {
    if constexpr (std::is_same_v<Stored, float>) {
      return stores32_;
    } else {
      return stores32u_;
    }
  }

  RasterScene scene_;  // the scene's triangles in scene order
  Rasterizer raster_;
  tbb::enumerable_thread_specific<TileDepthBuffers<float>> stores32_;      // float32 and reversed-Z
  tbb::enumerable_thread_specific<TileDepthBuffers<uint32_t>> stores32u_;  // 24- and 16-bit
  tbb::enumerable_thread_specific<WinnerTable> winner_tables_;             // float formats
  // The explain pictures': the whole picture's stored depth and fragments tested per pixel.
  std::vector<float> zbuf32_;
  std::vector<uint32_t> zbuf32u_;
  std::vector<uint32_t> tested_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& zbuffer_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"zbuffer",
                    "z-buffer: scan conversion with plane-equation depth, top-left fill rule, SIMD "
                    "(Catmull 1974)",
                    {}};
    i.capabilities.depth_formats.assign(std::begin(kDepthFormats), std::end(kDepthFormats));
    // The frame's 12; the depth buffer and the counts are per tile (the explain pictures add the
    // whole picture's, 8 bytes a pixel).
    i.capabilities.bytes_per_pixel = 12;
    i.capabilities.options = {{"bins",
                               "how the picture is cut for the threads: bands of 32 scan lines, or "
                               "64 x 64 tiles (the frame is the same)",
                               {"bands", "tiles"},
                               "bands"},
                              {"output",
                               "what the frame holds: face ids and exact depth, or depth alone "
                               "(faster: no winners kept; the depth buffer's own values taken back "
                               "to view-axis depth, face ids all -1)",
                               {"all", "depth"},
                               "all"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_zbuffer() { return std::make_unique<ZBuffer>(); }

}  // namespace vsd
