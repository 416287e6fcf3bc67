// The A-buffer: anti-aliased, area-averaged visible surfaces with transparency.
// This work is based on: L. Carpenter, "The A-buffer, an Antialiased Hidden Surface Method",
// SIGGRAPH 1984 (Computer Graphics 18(3), 103-108): per pixel a list of fragments, each a face
// clipped to the pixel with a sub-pixel coverage mask (8 x 4 bits, from its edges' masks combined
// with XOR), a depth range and an opacity; opaque fragments covering the pixel replace what lies
// behind them; the resolve composites the list front to back through the masks, splitting
// fragments whose depths cross inside the pixel; pixel filters wider than the box are look-up
// tables of mask weights (notes 000 slides 9-13, notes 003).
//
// Per frame: the shared rasteriser (raster/rasterizer) clips, sets up and bins the triangles into
// 64 x 64 tiles with bounds of every pixel a triangle touches. Each tile, in parallel:
//  1. face ids and depth: the z-buffer's own inner loop at the pixel centres (raster/depth_test)
//     and the exact-depth resolve, so ids are those every other algorithm gives;
//  2. fragments: each triangle's covered samples, row by row (raster/scan.hpp), become per-pixel
//     masks inserted into the tile's FragmentBuffer;
//  3. colour: each pixel's resolve, weighted by the filter's table, into the pixel (box) or the
//     3 x 3 pixels around it (tent, Gaussian); a tile resolves the ring of pixels around it too,
//     so tiles never share what they write.
// Colours are flat Lambert (shade/flat.hpp) averaged in linear light, then sRGB-encoded.
#include "algorithms/abuffer/abuffer.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "algorithms/abuffer/coverage.hpp"
#include "algorithms/abuffer/filter.hpp"
#include "algorithms/abuffer/fragment_buffer.hpp"
#include "core/flat_scene.hpp"
#include "core/progress.hpp"
#include "core/threads.hpp"
#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "explain/text.hpp"
#include "raster/depth_format.hpp"
#include "raster/depth_test.hpp"
#include "raster/depth_test_simd.hpp"
#include "raster/rasterizer.hpp"
#include "raster/scan.hpp"
#include "raster/triangle_input.hpp"
#include "shade/flat.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {

namespace {

using abuffer::Fragment;
using abuffer::FragmentBuffer;
using abuffer::Mask;
using abuffer::Term;

constexpr int kTileSize = 64;
using Depth = DepthTraits<DepthFormat::kReversedFloat32>;

struct TileCounts {
  abuffer::InsertCounts insert;
  abuffer::ResolveCounts resolve;
  uint64_t covered = 0;
};

const abuffer::FilterTable& filter_table(abuffer::PixelFilter f) {
  static const std::array<abuffer::FilterTable, 3> tables = {
      abuffer::FilterTable(abuffer::PixelFilter::kBox),
      abuffer::FilterTable(abuffer::PixelFilter::kTent),
      abuffer::FilterTable(abuffer::PixelFilter::kGaussian)};
  return tables[size_t(f)];
}

// Every fragment of the triangles of tile `t`, inserted into `buf` (reset to the tile).
void insert_fragments(const Rasterizer& raster, int t, const TileRect& r,
                      std::span<const int32_t> face_of, FragmentBuffer& buf,
                      abuffer::InsertCounts& counts) {
  using abuffer::kMaskColumns;
  using abuffer::kMaskRows;
  const int tw = r.x1 - r.x0;
  raster.for_each_triangle(t, [&](const RasterTriangle& tri) {
    const int32_t face = face_of[tri.prim];
    int y = -1;
    int first[kMaskRows], last[kMaskRows];
    // One scan line's four sample rows, as masks of the pixels they touch.
    const auto flush = [&] {
      int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
      for (int j = 0; j < kMaskRows; ++j) {
        if (first[j] <= last[j]) lo = std::min(lo, first[j]), hi = std::max(hi, last[j]);
      }
      const int x0 = std::max(r.x0, lo / kMaskColumns), x1 = std::min(r.x1 - 1, hi / kMaskColumns);
      // Pixels [inner0, inner1] lie inside all four rows' spans: their masks are full.
      const int inner0 =
                    (*std::max_element(first, first + kMaskRows) + kMaskColumns - 1) / kMaskColumns,
                inner1 = (*std::min_element(last, last + kMaskRows) + 1) / kMaskColumns - 1;
      for (int x = x0; x <= x1; ++x) {
        Mask m = abuffer::kFullMask;
        if (x < inner0 || x > inner1) {
          m = 0;
          for (int j = 0; j < kMaskRows; ++j) {
            m |= Mask{abuffer::span_row_mask(first[j], last[j], x)} << (j * kMaskColumns);
          }
          if (!m) continue;
        }
        buf.insert(size_t(y - r.y0) * size_t(tw) + size_t(x - r.x0),
                   Fragment::make(tri.z_at(x, y), tri.z.a, tri.z.b, m, face), counts);
      }
    };
    for_each_sample_span<kMaskColumns, kMaskRows>(tri, r.y0, r.y1, [&](int row, int a, int b) {
      if (row / kMaskRows != y) {
        if (y >= 0) flush();
        y = row / kMaskRows;
        std::fill(std::begin(first), std::end(first), 1);
        std::fill(std::begin(last), std::end(last), 0);
      }
      first[row % kMaskRows] = a, last[row % kMaskRows] = b;
    });
    if (y >= 0) flush();
  });
}

class ABuffer final : public Algorithm {
 public:
  ABuffer() : Algorithm(abuffer_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    materials_ = scene.materials, light_ = scene.light, background_ = scene.background;
    scene_.build(scene, flatten(scene));
    opacity_.resize(scene_.faces.material.size());
    for (size_t f = 0; f < opacity_.size(); ++f) {
      opacity_[f] = materials_[scene_.faces.material[f]].opacity;
    }
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const int w = view.width, h = view.height;
    const size_t pixels = size_t(w) * h;
    frame.reshape(w, h);
    frame.color.resize(pixels);
    const abuffer::FilterTable& filter =
        filter_table(abuffer::filter_from_name(option(options, "filter")));
    const int reach = filter.radius();
    const bool explain = !options.explain_dir.empty();
    if (explain) counts_.assign(pixels, 0);

    size_t culled = 0;
    std::vector<uint8_t> drawn;
    const RasterInput input = scene_.culled_input(view.camera, options.cull, drawn, culled);
    colors_.clear();
    for (const glm::dvec3& c : face_linear_colors(scene_.faces, materials_, light_, view)) {
      colors_.push_back(glm::vec3(c));
    }
    srgb_.clear();
    for (const glm::vec3& c : colors_) srgb_.push_back(encode_srgb(glm::dvec3(c)));
    background_srgb_ = encode_srgb(glm::dvec3(background_));

    tbb::task_arena& arena = arena_(options.threads);
    std::vector<TileCounts> tile_counts;
    tbb::enumerable_thread_specific<FragmentBuffer> buffers;
    tbb::enumerable_thread_specific<TileDepthBuffers<float>> centres;
    tbb::enumerable_thread_specific<WinnerTable> winners;
    tbb::enumerable_thread_specific<std::vector<glm::vec3>> sums;
    const auto tile_work = [&](int t) {
      const TileRect r = raster_.tile(t);
      TileCounts& counts = tile_counts[size_t(t)];
      // 1. Face ids and depth at the pixel centres: the z-buffer's depth test and resolve, in
      // buffers of the tile's own.
      const DepthBuffers<float> centre = centres.local().reset(r, Depth::kClear, false);
      DepthTestCounts tested;
      counts.covered = depth_test_and_resolve_simd(true, raster_, t, r, centre, tested,
                                                   winners.local(), view, scene_.planes, frame);
      // 2. Fragments, of the tile and (wide filters) the pixels around it that its pixels'
      // filters reach: the triangles were binned with that margin.
      const TileRect e{std::max(0, r.x0 - reach), std::max(0, r.y0 - reach),
                       std::min(w, r.x1 + reach), std::min(h, r.y1 + reach)};
      const int ew = e.x1 - e.x0;
      FragmentBuffer& buf = buffers.local();
      buf.reset(size_t(ew) * (e.y1 - e.y0), opacity_);
      insert_fragments(raster_, t, e, input.face, buf, counts.insert);
      // 3. Colour.
      if (explain) {
        for (int y = r.y0; y < r.y1; ++y) {
          for (int x = r.x0; x < r.x1; ++x) {
            counts_[frame.pixel(x, y)] =
                uint32_t(buf.fragments(size_t(y - e.y0) * ew + size_t(x - e.x0)));
          }
        }
      }
      if (reach) {
        filter_tile(filter, buf, r, e, frame, sums.local(), counts.resolve);
      } else {
        box_tile(filter, buf, r, frame, counts.resolve);
      }
    };

    arena.execute([&] {
      raster_.setup(view, input, kTileSize, kTileSize, Depth::kReversed, true, reach);
      tile_counts.assign(size_t(raster_.tiles()), TileCounts{});
      ProgressReporter progress(options.progress, raster_.tiles());  // many layers take long
      tbb::parallel_for(0, raster_.tiles(), [&](int t) {
        tile_work(t);
        progress.step();
      });
    });

    TileCounts total;
    for (const TileCounts& c : tile_counts) {
      total.covered += c.covered;
      total.insert.inserted += c.insert.inserted;
      total.insert.hidden += c.insert.hidden;
      total.insert.merges += c.insert.merges;
      total.resolve.pixels += c.resolve.pixels;
      total.resolve.fragments += c.resolve.fragments;
      total.resolve.list_pixels += c.resolve.list_pixels;
      total.resolve.splits += c.resolve.splits;
      total.resolve.max_fragments = std::max(total.resolve.max_fragments, c.resolve.max_fragments);
    }
    Stats& s = frame.stats;
    scene_.set_stats(s, culled, raster_.counts());
    s.set("pixels_covered", double(total.covered));
    s.set("fragments_inserted", double(total.insert.inserted));
    s.set("fragments_hidden", double(total.insert.hidden));
    s.set("fragment_merges", double(total.insert.merges));
    s.set("fragments_resolved", double(total.resolve.fragments));
    s.set("fragments_per_pixel_mean",
          total.resolve.pixels ? double(total.resolve.fragments) / double(total.resolve.pixels)
                               : 0.0);
    s.set("fragments_per_pixel_max", double(total.resolve.max_fragments));
    s.set("pixels_with_fragments", double(total.resolve.pixels));
    s.set("pixels_with_lists", double(total.resolve.list_pixels));
    s.set("fragment_splits", double(total.resolve.splits));
    s.set("filter_radius_pixels", double(reach));
    if (explain) explain_frame(options.explain_dir, view, input, total.resolve.max_fragments);
  }

  glm::vec3 color_of(int32_t face) const {
    return face < 0 ? glm::vec3(background_) : colors_[size_t(face)];
  }

  // The box filter: a pixel's colour is its own terms' mean. A pixel of one face (or of none) is
  // that face's flat colour, as shading gives it.
  void box_tile(const abuffer::FilterTable& filter, FragmentBuffer& buf, const TileRect& r,
                Frame& frame, abuffer::ResolveCounts& counts) const {
    const size_t tw = size_t(r.x1 - r.x0);
    for (int y = r.y0; y < r.y1; ++y) {
      Rgba8* out = frame.color.data() + frame.pixel(0, y);
      for (int x = r.x0; x < r.x1; ++x) {
        const size_t p = size_t(y - r.y0) * tw + size_t(x - r.x0);
        const int32_t plain = buf.resolve_plain(p, counts);
        if (plain != FragmentBuffer::kList) {
          out[x] = plain < 0 ? background_srgb_ : srgb_[size_t(plain)];
          continue;
        }
        glm::vec3 sum(0.0f);
        buf.resolve(p, counts, [&](const Term& t) {
          sum += color_of(t.face) * (t.weight * filter.weight(0, 0, t.mask));
        });
        out[x] = encode_srgb(glm::dvec3(sum));
      }
    }
  }

  // Filters over 3 x 3 pixels: every pixel of the tile and of the ring `e` around it adds its
  // terms, weighted by the filter's table, to the tile's pixels within reach; the sums are then
  // normalised (near the image's edges, over the samples there) and encoded.
  void filter_tile(const abuffer::FilterTable& filter, FragmentBuffer& buf, const TileRect& r,
                   const TileRect& e, Frame& frame, std::vector<glm::vec3>& sum,
                   abuffer::ResolveCounts& counts) const {
    const int tw = r.x1 - r.x0, ew = e.x1 - e.x0;
    sum.assign(size_t(tw) * size_t(r.y1 - r.y0), glm::vec3(0.0f));
    abuffer::ResolveCounts ring;  // the ring's pixels are counted by their own tiles
    for (int y = e.y0; y < e.y1; ++y) {
      for (int x = e.x0; x < e.x1; ++x) {
        const size_t p = size_t(y - e.y0) * ew + size_t(x - e.x0);
        const bool inside = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
        // The pixel q = (x, y) - (dx, dy) weighs this pixel's samples as the offset (dx, dy).
        const auto add = [&](const Term& t) {
          const glm::vec3 c = color_of(t.face) * t.weight;
          const bool full = t.mask == abuffer::kFullMask;
          for (int dy = -1; dy <= 1; ++dy) {
            const int qy = y - dy;
            if (qy < r.y0 || qy >= r.y1) continue;
            glm::vec3* row = sum.data() + size_t(qy - r.y0) * tw;
            for (int dx = -1; dx <= 1; ++dx) {
              const int qx = x - dx;
              if (qx < r.x0 || qx >= r.x1) continue;
              row[qx - r.x0] += c * (full ? filter.full(dx, dy) : filter.weight(dx, dy, t.mask));
            }
          }
        };
        abuffer::ResolveCounts& into = inside ? counts : ring;
        const int32_t plain = buf.resolve_plain(p, into);
        if (plain != FragmentBuffer::kList) {
          add(Term{plain, 1.0f, abuffer::kFullMask});
        } else {
          buf.resolve(p, into, add);
        }
      }
    }
    const int w = frame.width, h = frame.height;
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        float norm = 1.0f;
        if (x == 0 || y == 0 || x == w - 1 || y == h - 1) {
          norm = 0.0f;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h)
                norm += filter.full(dx, dy);
            }
          }
        }
        frame.color[frame.pixel(x, y)] =
            encode_srgb(glm::dvec3(sum[size_t(y - r.y0) * tw + size_t(x - r.x0)] / norm));
      }
    }
  }

  void explain_frame(const std::string& dir, const View& view, const RasterInput& input,
                     uint32_t max_count);

  std::vector<Material> materials_;
  DirectionalLight light_;
  glm::vec3 background_{0.0f};
  RasterScene scene_;
  std::vector<float> opacity_;     // per face id, from its material
  std::vector<glm::vec3> colors_;  // per face id, linear, for the view rendered
  std::vector<Rgba8> srgb_;        // the same encoded
  Rgba8 background_srgb_;
  Rasterizer raster_;
  std::vector<uint32_t> counts_;  // explain: fragments per pixel
  ArenaCache arena_;
};

// Pixels whose lists the explain picture shows: the one with the most fragments, then others with
// lists spread over the picture, at most `n`.
std::vector<size_t> pixels_to_show(const std::vector<uint32_t>& counts, size_t n) {
  std::vector<size_t> lists;
  for (size_t p = 0; p < counts.size(); ++p) {
    if (counts[p] >= 2) lists.push_back(p);
  }
  std::vector<size_t> shown;
  if (lists.empty()) return shown;
  shown.push_back(*std::max_element(lists.begin(), lists.end(),
                                    [&](size_t a, size_t b) { return counts[a] < counts[b]; }));
  for (size_t k = 1; k < n && k <= lists.size(); ++k) {
    const size_t p = lists[(lists.size() * k) / n];
    if (std::find(shown.begin(), shown.end(), p) == shown.end()) shown.push_back(p);
  }
  return shown;
}

void ABuffer::explain_frame(const std::string& dir, const View& view, const RasterInput& input,
                            uint32_t max_count) {
  using abuffer::kMaskColumns;
  using abuffer::kMaskRows;
  make_explain_folder(dir);
  const int w = view.width, h = view.height;
  // The scale stops at 8: a few pixels where many tiny triangles meet would leave the rest dark.
  constexpr uint32_t kHottest = 8;
  const uint32_t hottest = std::clamp(max_count, 1u, kHottest);
  std::string quantity = "fragments in the pixel's list (most: " + std::to_string(max_count);
  if (max_count > hottest) quantity += "; the scale ends at " + std::to_string(hottest);
  write_png(dir + "/fragments_per_pixel.png",
            heatmap_picture(w, h, counts_, hottest,
                            {"A-buffer: fragments per pixel (1 = a plain entry)", quantity + ")",
                             "0: no fragment (background)"}));

  // A zoomed picture of a few pixels: one row each, a panel per fragment (front to back) showing
  // its mask in its colour, then the samples as the resolve composites them.
  constexpr int kCell = 20, kPanel = kCell * kMaskColumns, kGap = 12, kLabel = 22;
  constexpr size_t kMaxPanels = 6;
  const std::vector<size_t> shown = pixels_to_show(counts_, 4);
  struct Row {
    int x, y;
    std::vector<Fragment> list;
  };
  std::vector<Row> rows;
  FragmentBuffer buf;
  for (size_t p : shown) {
    const int x = int(p % size_t(w)), y = int(p / size_t(w));
    const int t = (y / kTileSize) * ((w + kTileSize - 1) / kTileSize) + x / kTileSize;
    const TileRect r = raster_.tile(t);
    buf.reset(size_t(r.x1 - r.x0) * (r.y1 - r.y0), opacity_);
    abuffer::InsertCounts ignored;
    insert_fragments(raster_, t, r, input.face, buf, ignored);
    Row row{x, y, {}};
    buf.fragments(size_t(y - r.y0) * (r.x1 - r.x0) + size_t(x - r.x0), row.list);
    rows.push_back(std::move(row));
  }
  const int panel_h = kCell * 2 * kMaskRows;  // a pixel is square: cells are twice as tall
  const int width = std::max(w, kGap + int(kMaxPanels + 1) * (kPanel + kGap));
  const int row_h = panel_h + kLabel + kGap;
  Frame image(width, std::max(1, int(rows.size())) * row_h + kGap);
  image.color.assign(size_t(image.width) * image.height, Rgba8{24, 24, 28, 255});
  const Rgba8 empty{56, 56, 64, 255};
  const glm::vec3 background(background_);
  const auto srgb = [](const glm::vec3& c) { return encode_srgb(glm::dvec3(c)); };
  const auto draw_mask = [&](int px, int py, const auto& sample_color) {
    for (int j = 0; j < kMaskRows; ++j) {
      for (int i = 0; i < kMaskColumns; ++i) {
        const int cx = px + i * kCell, cy = py + j * 2 * kCell;
        fill_rect(image, cx, cy, cx + kCell - 1, cy + 2 * kCell - 1, sample_color(i, j));
      }
    }
  };
  const TextStyle style{1, Rgba8{230, 230, 230, 255}, std::nullopt};
  for (size_t k = 0; k < rows.size(); ++k) {
    const Row& row = rows[k];
    const int top = kGap + int(k) * row_h;
    std::vector<Fragment> list = row.list;
    size_t panel = 0;
    for (const Fragment& f : list) {
      if (panel + 1 >= kMaxPanels) {
        draw_text(image, kGap + int(panel - 1) * (kPanel + kGap), top + panel_h + 4 + kLabel / 2,
                  "+" + std::to_string(list.size() - panel) + " more behind", style);
        break;
      }
      const int left = kGap + int(panel++) * (kPanel + kGap);
      const Rgba8 c = srgb(colors_[size_t(f.face)]);
      draw_mask(left, top,
                [&](int i, int j) { return (f.mask >> (j * kMaskColumns + i)) & 1u ? c : empty; });
      draw_text(image, left, top + panel_h + 4,
                "face " + std::to_string(f.face) +
                    " a=" + std::to_string(opacity_[size_t(f.face)]).substr(0, 4),
                style);
    }
    // The resolve, sample by sample: each sample composites the fragments covering it, front to
    // back (after the splits of crossing depths, which the resolve makes the same way).
    std::array<glm::vec3, abuffer::kMaskSamples> sample;
    sample.fill(glm::vec3(0.0f));
    FragmentBuffer one;
    one.reset(1, opacity_);
    abuffer::InsertCounts ignored;
    for (const Fragment& f : list) one.insert(0, f, ignored);
    abuffer::ResolveCounts rc;
    one.resolve(0, rc, [&](const Term& t) {
      const glm::vec3 c = (t.face < 0 ? background : colors_[size_t(t.face)]) * t.weight;
      for (int b = 0; b < abuffer::kMaskSamples; ++b) {
        if ((t.mask >> b) & 1u) sample[size_t(b)] += c;
      }
    });
    const int left = kGap + int(panel) * (kPanel + kGap);
    draw_mask(left, top, [&](int i, int j) { return srgb(sample[size_t(j * kMaskColumns + i)]); });
    draw_text(image, left, top + panel_h + 4,
              "pixel (" + std::to_string(row.x) + ", " + std::to_string(row.y) + ") resolved",
              style);
  }
  const Legend legend{std::nullopt,
                      "a row per pixel: its fragments front to back, then its samples resolved",
                      {{empty, "sample not covered"}}};
  write_png(
      dir + "/masks.png",
      explain_picture(image, "A-buffer: the 8 x 4 coverage masks of four pixels' lists", legend));
}

}  // namespace

const AlgorithmInfo& abuffer_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"abuffer",
                    "A-buffer: 8 x 4 sub-pixel coverage masks, fragment lists, transparency and "
                    "filtering (Carpenter 1984)",
                    {}};
    i.capabilities.depth_formats = {DepthFormat::kReversedFloat32};
    i.capabilities.transparency = true;
    // The frame's 12; the centre depth and the fragment lists are per tile.
    i.capabilities.bytes_per_pixel = 12;
    i.capabilities.options = {
        {"filter",
         "the pixel filter: box over the pixel, or tent / gaussian over the 3 x 3 pixels around it",
         {"box", "tent", "gaussian"},
         "box"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_abuffer() { return std::make_unique<ABuffer>(); }

}  // namespace vsd
