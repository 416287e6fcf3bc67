// The scan-line visible-surface algorithm: the picture one row at a time, visibility decided per
// span between edge crossings, with scan-line and edge coherence (scan_tables.hpp).
// This work is based on: W. J. Bouknight, "A Procedure for Generation of Three-Dimensional
// Half-Toned Computer Graphics Presentations", CACM 13(9), 1970; G. S. Watkins, "A Real Time
// Visible Surface Algorithm", PhD thesis, University of Utah, 1970 (spans split where penetrating
// planes cross); and, for the sorted-span option, M. Abrash, "Sorted Spans in Action" and the
// Quake engine's span buffer (Dr. Dobb's Sourcebook, 1996).
//
// The picture is cut into bands of rows, each run by its own tables from the band's first row, so
// bands run in parallel and the frame never depends on the thread count. A streamed render
// (RenderOptions::rows) hands each band's rows over in order through a pipeline of a few band
// buffers: memory is a fixed number of rows, whatever the height.
#include "algorithms/scanline/scanline.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "algorithms/scanline/scan_tables.hpp"
#include "core/progress.hpp"
#include "core/ray_generator.hpp"
#include "core/threads.hpp"
#include "explain/legend.hpp"
#include "explain/pictures.hpp"
#include "output/write_file.hpp"
#include "raster/rasterizer.hpp"
#include "raster/triangle_input.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

constexpr int kBandHeight = 32;
// Band buffers a streamed render keeps in flight: the rows it holds are this many bands.
constexpr int kStreamBands = 8;

// One band's rows, where the tables leave them: face (first the winning primitive, then after the
// resolve the face id) and depth, `width` per row.
struct BandRows {
  int band = 0;
  std::vector<int32_t> face;
  std::vector<float> depth;
};

class ScanLine final : public Algorithm {
 public:
  ScanLine() : Algorithm(scanline_info()) {}

 private:
  void build_scene(const Scene& scene) override { scene_.build(scene, flatten(scene)); }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    const int w = view.width, h = view.height;
    std::vector<uint8_t> drawn;
    size_t culled = 0;
    const RasterInput input = scene_.culled_input(view.camera, options.cull, drawn, culled);
    const bool coherence = option(options, "coherence") == "on";
    const bool sorted = option(options, "method") == "sorted-spans";
    const bool streamed = bool(options.rows);
    const bool explain = !options.explain_dir.empty();
    explain_row_ = std::clamp(options.explain_row < 0 ? h / 2 : options.explain_row, 0, h - 1);
    explain_text_.clear();
    if (explain) {
      kinds_.assign(size_t(w) * h, 0);
      explain_winners_.assign(size_t(w), -1);
    }
    if (streamed) {
      frame.width = w, frame.height = h;
      frame.face.clear(), frame.depth.clear(), frame.color.clear();
      frame.polygons.clear();
      frame.stats = Stats{};
    } else {
      frame.reshape(w, h);
    }

    tbb::task_arena& arena = arena_(options.threads);
    ScanStats total;
    uint64_t covered = 0;
    std::atomic<int> held{0}, held_max{0};
    arena.execute([&] {
      raster_.setup(view, input, w, kBandHeight, true);
      if (sorted) rank_front_to_back(input);
      const RayGenerator rays(view);
      const int bands = raster_.tiles();
      ProgressReporter progress(options.progress, bands);
      tbb::enumerable_thread_specific<ScanTables> tables;
      std::mutex stats_mutex;
      // Runs band b into rows laid out `w` per row from its first row.
      const auto run_band = [&](int b, int32_t* face, float* depth) {
        const TileRect r = raster_.tile(b);
        std::vector<const RasterTriangle*> triangles;
        raster_.for_each_triangle(b, [&](const RasterTriangle& t) { triangles.push_back(&t); });
        ScanTables& st = tables.local();
        st.clear_stats();
        st.begin_band(r.y0, r.y1, w, std::move(triangles), coherence,
                      sorted ? std::span<const uint32_t>(rank_) : std::span<const uint32_t>());
        uint64_t band_covered = 0;
        for (int y = r.y0; y < r.y1; ++y) {
          int32_t* row = face + size_t(y - r.y0) * w;
          uint8_t* kind = explain ? kinds_.data() + size_t(y) * w : nullptr;
          st.row(y, row, kind);
          if (explain && y == explain_row_) {
            std::copy(row, row + w, explain_winners_.begin());
            explain_text_ = st.describe(scene_.triangles.tri_face);
          }
          band_covered +=
              raster_.resolve_row(rays, scene_.planes, y, row, depth + size_t(y - r.y0) * w);
        }
        const std::lock_guard lock(stats_mutex);
        total.add(st.stats());
        covered += band_covered;
      };
      if (!streamed) {
        tbb::parallel_for(0, bands, [&](int b) {
          const size_t first = frame.pixel(0, raster_.tile(b).y0);
          run_band(b, frame.face.data() + first, frame.depth.data() + first);
          progress.step();
        });
        return;
      }
      // Streamed: bands rendered in parallel into a few buffers, handed over in order.
      std::vector<BandRows> pool(kStreamBands);
      std::vector<BandRows*> free_list;
      std::mutex pool_mutex;
      for (BandRows& p : pool) free_list.push_back(&p);
      int next = 0;
      tbb::parallel_pipeline(
          kStreamBands, tbb::make_filter<void, BandRows*>(
                            tbb::filter_mode::serial_in_order,
                            [&](tbb::flow_control& fc) -> BandRows* {
                              if (next == bands) {
                                fc.stop();
                                return nullptr;
                              }
                              BandRows* rows;
                              {
                                const std::lock_guard lock(pool_mutex);
                                rows = free_list.back();
                                free_list.pop_back();
                              }
                              const int now = ++held;
                              int seen = held_max.load();
                              while (now > seen && !held_max.compare_exchange_weak(seen, now)) {
                              }
                              rows->band = next++;
                              return rows;
                            }) &
                            tbb::make_filter<BandRows*, BandRows*>(
                                tbb::filter_mode::parallel,
                                [&](BandRows* rows) {
                                  const size_t n = size_t(w) * kBandHeight;
                                  rows->face.resize(n);
                                  rows->depth.resize(n);
                                  run_band(rows->band, rows->face.data(), rows->depth.data());
                                  return rows;
                                }) &
                            tbb::make_filter<BandRows*, void>(
                                tbb::filter_mode::serial_in_order, [&](BandRows* rows) {
                                  const TileRect r = raster_.tile(rows->band);
                                  for (int y = r.y0; y < r.y1; ++y) {
                                    const size_t at = size_t(y - r.y0) * w;
                                    options.rows(FrameRow{y,
                                                          {rows->face.data() + at, size_t(w)},
                                                          {rows->depth.data() + at, size_t(w)}});
                                  }
                                  progress.step();
                                  --held;
                                  const std::lock_guard lock(pool_mutex);
                                  free_list.push_back(rows);
                                }));
    });

    const SetupCounts& setup = raster_.counts();
    Stats& s = frame.stats;
    scene_.set_stats(s, culled, setup);
    s.set("rows", double(total.rows));
    s.set("spans", double(total.spans));
    s.set("crossings", double(total.crossings));
    s.set("depth_comparisons", double(total.depth_comparisons));
    s.set("penetration_splits", double(total.penetration_splits));
    s.set("coherent_rows", double(total.coherent_rows));
    s.set("coherence_tries", double(total.coherence_tries));
    s.set("coherence_reuses", double(total.coherence_reuses));
    s.set("crossing_sort_swaps", double(total.sort_swaps));
    s.set("active_triangles_mean", total.rows ? double(total.active_sum) / double(total.rows) : 0);
    s.set("active_triangles_max", double(total.active_max));
    s.set("in_triangles_max", double(total.in_max));
    s.set("pixels_covered", double(covered));
    if (sorted) {
      s.set("spans_inserted", double(total.spans_inserted));
      s.set("spans_hidden", double(total.spans_hidden));
      s.set("pixel_writes", double(total.pixel_writes));
    }
    s.set("rows_held_max", streamed ? double(held_max.load() * kBandHeight) : double(h));
    if (explain) write_explain(options.explain_dir, view, frame, streamed, sorted);
  }

  // The sorted-span variant's order: primitives by their nearest depth (ties in drawing order).
  void rank_front_to_back(const RasterInput& input) {
    const size_t n = input.primitives();
    std::vector<uint32_t> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return raster_.depth_range(a).x < raster_.depth_range(b).x;
    });
    rank_.resize(n);
    for (uint32_t k = 0; k < n; ++k) rank_[order[k]] = k;
  }

  void write_explain(const std::string& dir, const View& view, const Frame& frame, bool streamed,
                     bool sorted) const {
    make_explain_folder(dir);
    const int w = view.width, h = view.height;
    const std::string row = std::to_string(explain_row_);
    const std::string text =
        "scan line " + row + " of " + std::to_string(h) + " (y down)\n" + explain_text_;
    write_file(dir + "/scanline_row.txt", text.data(), text.size());

    // How each pixel's span was decided, with the explained row marked.
    const Rgba8 colors[5] = {{20, 24, 48, 255},
                             {120, 120, 120, 255},
                             {230, 140, 40, 255},
                             {60, 170, 90, 255},
                             {220, 50, 60, 255}};
    Frame pic(w, h);
    pic.color.resize(size_t(w) * h);
    for (size_t i = 0; i < pic.color.size(); ++i) pic.color[i] = colors[kinds_[i]];
    for (int x = 0; x < w; ++x) pic.color[pic.pixel(x, explain_row_)] = Rgba8{255, 255, 255, 255};
    const Legend legend =
        sorted ? Legend{std::nullopt,
                        "row " + row + " in white (sorted spans, nearest first)",
                        {{colors[0], "background"},
                         {colors[1], "a span inserted where the row was empty"},
                         {colors[2], "a span that won an overlap by depth"}}}
               : Legend{std::nullopt,
                        "row " + row + " in white",
                        {{colors[0], "background"},
                         {colors[1], "one triangle in"},
                         {colors[2], "decided by depth"},
                         {colors[3], "the previous row's winner, still nearest (coherence)"},
                         {colors[4], "after a split where two planes cross"}}};
    write_png(dir + "/scanline_coherence.png",
              explain_picture(pic, "scan line: how each span was decided", legend));

    // The explained row's spans, coloured by visible face, as a strip under the picture's ids.
    const int strip = std::max(24, h / 12);
    Frame spans(w, h + strip);
    spans.color.resize(size_t(w) * (h + strip));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int32_t f = streamed ? -1 : frame.face[frame.pixel(x, y)];
        const uint8_t g = f < 0 ? 30 : 90;
        spans.color[spans.pixel(x, y)] =
            y == explain_row_ ? Rgba8{255, 255, 255, 255} : Rgba8{g, g, g, 255};
      }
    }
    for (int x = 0; x < w; ++x) {
      const int32_t prim = explain_winners_[size_t(x)];
      const bool edge = x > 0 && explain_winners_[size_t(x - 1)] != prim;
      Rgba8 c{20, 24, 48, 255};
      if (prim >= 0) {
        const uint32_t hash = uint32_t(scene_.triangles.tri_face[size_t(prim)]) * 2654435761u;
        c = heat_color(0.2 + 0.8 * double(hash >> 8) / double(1u << 24));
      }
      for (int y = h; y < h + strip; ++y) {
        spans.color[spans.pixel(x, y)] = edge ? Rgba8{255, 255, 255, 255} : c;
      }
    }
    write_png(dir + "/scanline_spans.png",
              explain_picture(
                  spans,
                  "scan line: row " + row + "'s spans below the picture, a colour per visible face",
                  Legend{std::nullopt, "white ticks: span ends", {}}));
  }

  RasterScene scene_;
  Rasterizer raster_;
  std::vector<uint32_t> rank_;  // sorted spans: per primitive, its place front to back
  int explain_row_ = 0;
  std::string explain_text_;
  std::vector<uint8_t> kinds_;
  std::vector<int32_t> explain_winners_;
  ArenaCache arena_;
};

}  // namespace

const AlgorithmInfo& scanline_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{"scanline",
                    "scan-line: edge and active-edge tables, in/out flags, visibility per span, "
                    "penetrations split; streams rows (Bouknight 1970, Watkins 1970)",
                    {}};
    i.capabilities.streaming_rows = true;
    i.capabilities.rows_held = kStreamBands * kBandHeight;
    i.capabilities.options = {
        {"method",
         "edges: crossings sorted by x with in/out flags, visibility per span; sorted-spans: the "
         "Quake renderer's span buffer, each row's spans inserted nearest first into a list of "
         "disjoint pieces (the same frame)",
         {"edges", "sorted-spans"},
         "edges"},
        {"coherence",
         "keep the crossings' order from row to row and reuse the previous row's winner of a span "
         "whose crossings kept it, or decide every row afresh (the same frame)",
         {"on", "off"},
         "on"}};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_scanline() { return std::make_unique<ScanLine>(); }

}  // namespace vsd
