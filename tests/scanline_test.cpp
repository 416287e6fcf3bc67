// The scan-line algorithm: its tables against the shared rasteriser's coverage and a per-pixel
// brute force, penetration splits, coherence, streaming and the explain output.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "algorithms/scanline/scan_tables.hpp"
#include "raster/scan.hpp"
#include "raster/triangle_setup.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

// Set-up triangles (reversed depth keys) from pixel-space corners at world depths, as the
// algorithm gets them from the rasteriser.
struct Soup {
  View view;
  RasterTriangles tris;
};

Soup make_soup(int w, int h, const std::vector<std::array<glm::dvec3, 3>>& corners) {
  Soup s{test::pixel_view(w, h), {}};
  const glm::dmat4 mvp =
      projection_matrix(s.view.camera, double(w) / h) * view_matrix(s.view.camera);
  const Viewport vp(s.view, true);
  SetupCounts counts;
  for (size_t i = 0; i < corners.size(); ++i) {
    glm::dvec4 clip[3];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& c = corners[i][size_t(k)];
      clip[k] = mvp * glm::dvec4(c.x, -c.y, c.z, 1.0);
    }
    setup_triangle(vp, clip, uint32_t(i), s.tris, counts);
  }
  return s;
}

// Random triangles, some with corners on pixel centres, horizontal edges or a sliver's width, at
// random depths in [-8, 8] (so many penetrate each other).
std::vector<std::array<glm::dvec3, 3>> random_corners(int n, int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-5, w + 5), uy(-5, h + 5), uz(-8, 8);
  std::vector<std::array<glm::dvec3, 3>> out;
  for (int i = 0; i < n; ++i) {
    std::array<glm::dvec3, 3> t;
    for (auto& c : t) c = {ux(rng), uy(rng), uz(rng)};
    switch (i % 4) {
      case 1:  // corners on pixel centres
        for (auto& c : t) c.x = std::floor(c.x) + 0.5, c.y = std::floor(c.y) + 0.5;
        break;
      case 2:  // a horizontal edge on a row of centres
        t[1].y = t[0].y = std::floor(t[0].y) + 0.5;
        break;
      case 3:  // a sliver
        t[2] = t[0] + (t[1] - t[0]) * 0.5 + glm::dvec3(0.3, 0.2, 0.1);
        break;
      default:
        break;
    }
    out.push_back(t);
  }
  return out;
}

// Per pixel, the triangle the scan-line's rule picks by brute force: among the triangles covering
// the pixel (the rasteriser's spans), the largest reversed key, the first drawn on a tie.
std::vector<int32_t> brute_force(const Soup& s) {
  const int w = s.view.width, h = s.view.height;
  std::vector<int32_t> win(size_t(w) * h, -1);
  std::vector<double> key(win.size(), 0);
  for (const RasterTriangle& t : s.tris) {
    for_each_span(t, 0, h, [&](int y, int x0, int x1) {
      for (int x = x0; x <= x1; ++x) {
        const size_t p = size_t(y) * w + x;
        const double k = t.z_at(x, y);
        const int32_t w0 = win[p];
        if (w0 < 0 || k > key[p] || (k == key[p] && int32_t(t.prim) < w0)) {
          win[p] = int32_t(t.prim), key[p] = k;
        }
      }
    });
  }
  return win;
}

std::vector<int32_t> scan(const Soup& s, int band, bool coherence, ScanStats* stats = nullptr,
                          std::span<const uint32_t> rank = {}) {
  const int w = s.view.width, h = s.view.height;
  std::vector<int32_t> win(size_t(w) * h, -2);
  ScanTables tables;
  for (int y0 = 0; y0 < h; y0 += band) {
    const int y1 = std::min(h, y0 + band);
    std::vector<const RasterTriangle*> in_band;
    for (const RasterTriangle& t : s.tris) {
      if (t.ymin < y1 && t.ymax >= y0) in_band.push_back(&t);
    }
    tables.begin_band(y0, y1, w, in_band, coherence, rank);
    for (int y = y0; y < y1; ++y) tables.row(y, win.data() + size_t(y) * w);
  }
  if (stats) *stats = tables.stats();
  return win;
}

TEST(ScanTables, SpansCoverWhatTheRasteriserCovers) {
  // One triangle at a time: the crossings give exactly the rasteriser's pixels, row by row, for
  // corners on centres, horizontal edges on rows of centres, slivers and clipped triangles.
  const auto corners = random_corners(400, 61, 47, 7);
  for (size_t i = 0; i < corners.size(); ++i) {
    const Soup s = make_soup(61, 47, {corners[i]});
    if (s.tris.empty()) continue;
    SCOPED_TRACE("triangle " + std::to_string(i));
    ASSERT_EQ(scan(s, 16, true), brute_force(s));
  }
}

TEST(ScanTables, VisibleSpansMatchAPerPixelBruteForce) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const Soup s = make_soup(97, 71, random_corners(60, 97, 71, seed));
    SCOPED_TRACE("seed " + std::to_string(seed));
    ScanStats on, off;
    const std::vector<int32_t> expected = brute_force(s);
    EXPECT_EQ(scan(s, 32, true, &on), expected);
    EXPECT_EQ(scan(s, 7, false, &off), expected) << "bands and coherence change nothing";
    EXPECT_GT(on.penetration_splits, 0u) << "random depths penetrate";
    EXPECT_GT(on.depth_comparisons, 0u);
    // The sorted-span variant, in drawing order and in reverse: the same pixels.
    for (const bool reverse : {false, true}) {
      std::vector<uint32_t> rank(s.tris.size() + 60);
      for (uint32_t i = 0; i < rank.size(); ++i) rank[i] = reverse ? uint32_t(rank.size()) - i : i;
      ScanStats sorted;
      EXPECT_EQ(scan(s, 16, true, &sorted, rank), expected) << (reverse ? "reversed" : "in order");
      EXPECT_EQ(sorted.pixel_writes, uint64_t(std::count_if(expected.begin(), expected.end(),
                                                            [](int32_t v) { return v >= 0; })))
          << "each covered pixel written once";
    }
  }
}

// Triangles fanned around a shared corner exactly on a pixel centre, all in one plane: every
// pixel the fan covers is in exactly one triangle, so the in/out flags toggle cleanly there.
TEST(ScanTables, FanAroundAPixelCentreTogglesCleanly) {
  std::vector<std::array<glm::dvec3, 3>> fan;
  const glm::dvec3 c(20.5, 15.5, 0);
  for (int k = 0; k < 12; ++k) {
    const double a0 = k * glm::pi<double>() / 6, a1 = (k + 1) * glm::pi<double>() / 6;
    fan.push_back({c, c + 12.0 * glm::dvec3(std::cos(a0), std::sin(a0), 0),
                   c + 12.0 * glm::dvec3(std::cos(a1), std::sin(a1), 0)});
  }
  const Soup s = make_soup(41, 31, fan);
  const std::vector<int32_t> win = scan(s, 8, true);
  EXPECT_EQ(win, brute_force(s));
  EXPECT_NE(win[size_t(15) * 41 + 20], -1) << "the shared centre is covered once";
  int covered = 0;
  for (const RasterTriangle& t : s.tris) {
    for_each_span(t, 0, 31, [&](int, int x0, int x1) { covered += x1 - x0 + 1; });
  }
  EXPECT_EQ(covered, int(std::count_if(win.begin(), win.end(), [](int32_t v) { return v >= 0; })))
      << "no pixel in two triangles of the fan";
}

// Two quads crossing in depth along x = 32: each row's span is split exactly there.
TEST(ScanTables, PenetratingPlanesSplitTheSpan) {
  const Soup s = make_soup(64, 8,
                           {{glm::dvec3(0, 0, -4), {64, 0, 4}, {64, 8, 4}},  // A: nearer right
                            {glm::dvec3(0, 0, -4), {64, 8, 4}, {0, 8, -4}},
                            {glm::dvec3(0, 0, 4), {64, 0, -4}, {64, 8, -4}},  // B: nearer left
                            {glm::dvec3(0, 0, 4), {64, 8, -4}, {0, 8, 4}}});
  ScanStats stats;
  const std::vector<int32_t> win = scan(s, 8, true, &stats);
  EXPECT_EQ(win, brute_force(s));
  EXPECT_GE(stats.penetration_splits, 8u) << "a split on every row";
  for (int y = 0; y < 8; ++y) {
    EXPECT_GE(win[size_t(y) * 64 + 30], 2) << "B in front left of the crossing, row " << y;
    EXPECT_LE(win[size_t(y) * 64 + 33], 1) << "A in front right of it, row " << y;
  }
}

// The edge table hands triangles over by first row, each row's in drawing order: the active table
// lists them in the order they entered.
TEST(ScanTables, TrianglesEnterByFirstRowThenDrawingOrder) {
  const Soup s = make_soup(32, 16,
                           {{glm::dvec3(2, 5.2, 0), {20, 5.2, 0}, {4, 14, 0}},
                            {glm::dvec3(10, 2.2, 1), {30, 2.2, 1}, {12, 15, 1}},
                            {glm::dvec3(1, 2.7, 2), {9, 3, 2}, {2, 12, 2}}});
  ASSERT_EQ(s.tris.size(), 3u);
  ScanTables tables;
  std::vector<const RasterTriangle*> all;
  for (const RasterTriangle& t : s.tris) all.push_back(&t);
  tables.begin_band(0, 16, 32, all, true);
  std::vector<int32_t> row(32);
  for (int y = 0; y <= 6; ++y) tables.row(y, row.data());
  const std::vector<int32_t> face{10, 11, 12};
  const std::string text = tables.describe(face);
  const size_t first = text.find("#0 face 11"), second = text.find("#1 face 12"),
               third = text.find("#2 face 10");
  EXPECT_NE(first, std::string::npos) << text;
  EXPECT_NE(second, std::string::npos) << text;
  EXPECT_NE(third, std::string::npos) << text;
}

TEST(ScanTables, DescribeListsCrossingsInOrder) {
  const Soup s = make_soup(32, 16,
                           {{glm::dvec3(2, 2, 0), {20, 3, 0}, {4, 14, 0}},
                            {glm::dvec3(10, 1, 1), {30, 8, 1}, {12, 15, 1}}});
  ScanTables tables;
  std::vector<const RasterTriangle*> all;
  for (const RasterTriangle& t : s.tris) all.push_back(&t);
  tables.begin_band(0, 16, 32, all, true);
  std::vector<int32_t> row(32);
  for (int y = 0; y <= 8; ++y) tables.row(y, row.data());
  const std::vector<int32_t> face{7, 9};
  const std::string text = tables.describe(face);
  EXPECT_NE(text.find("face 7"), std::string::npos) << text;
  EXPECT_NE(text.find("face 9"), std::string::npos) << text;
  const size_t in = text.find("IN "), out = text.find("OUT");
  ASSERT_NE(in, std::string::npos);
  ASSERT_NE(out, std::string::npos);
  EXPECT_LT(in, out) << "the first crossing goes in";
}

TEST(Scanline, CoherenceChangesNothingButTheWork) {
  const Scene s = default_scene();
  const View v = test::framed(s, 400, 300);
  RenderOptions off;
  off.params["coherence"] = "off";
  const Frame a = test::render_with("scanline", s, v), b = test::render_with("scanline", s, v, off);
  EXPECT_EQ(a.face, b.face);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_GT(a.stats.get("coherent_rows"), 0.0);
  EXPECT_EQ(b.stats.get("coherent_rows"), 0.0);
  EXPECT_GT(a.stats.get("coherence_reuses"), 0.5 * a.stats.get("coherence_tries"));
  EXPECT_GT(a.stats.get("coherence_reuses"), 100.0);
  EXPECT_EQ(b.stats.get("coherence_tries"), 0.0);

  EXPECT_GT(a.stats.get("penetration_splits"), 0.0) << "the default scene's boxes interpenetrate";
  EXPECT_GE(test::face_agreement(a, test::render_with("raycast", s, v)), 0.999);
}

TEST(Scanline, SortedSpansDrawTheSameFrame) {
  const Scene s = default_scene();
  const View v = test::framed(s, 400, 300);
  RenderOptions o;
  o.params["method"] = "sorted-spans";
  const Frame edges = test::render_with("scanline", s, v),
              spans = test::render_with("scanline", s, v, o);
  EXPECT_EQ(spans.face, edges.face);
  EXPECT_EQ(spans.depth, edges.depth);
  EXPECT_EQ(spans.stats.get("pixel_writes"), spans.stats.get("pixels_covered"));
  EXPECT_GT(spans.stats.get("spans_hidden"), 0.2 * spans.stats.get("spans_inserted"))
      << "nearest first, much of what comes later is hidden at once";
  EXPECT_GT(spans.stats.get("penetration_splits"), 0.0);
}

// A tall streamed render: rows arrive once each, in order, never more than the capability's rows
// in flight, and they are the frame's rows.
TEST(Scanline, StreamedRowsComeInOrderAndFewAtATime) {
  const Scene s = default_scene();
  View v = test::framed(s, 48, 6000);
  const Frame whole = test::render_with("scanline", s, v);
  RenderOptions o;
  int expected = 0;
  size_t mismatches = 0;
  o.rows = [&](const FrameRow& r) {
    ASSERT_EQ(r.y, expected++);
    ASSERT_EQ(r.face.size(), 48u);
    for (int x = 0; x < 48; ++x) {
      mismatches += r.face[size_t(x)] != whole.face[whole.pixel(x, r.y)];
      mismatches +=
          r.depth[size_t(x)] != whole.depth[whole.pixel(x, r.y)] &&
          !(std::isinf(r.depth[size_t(x)]) && std::isinf(whole.depth[whole.pixel(x, r.y)]));
    }
  };
  for (const int threads : {1, 2}) {
    expected = 0;
    o.threads = threads;
    const Frame f = test::render_with("scanline", s, v, o);
    EXPECT_EQ(expected, 6000);
    EXPECT_EQ(mismatches, 0u);
    EXPECT_TRUE(f.face.empty()) << "a streamed frame holds no pixels";
    EXPECT_EQ(f.width, 48);
    EXPECT_EQ(f.height, 6000);
    EXPECT_LE(f.stats.get("rows_held_max"),
              double(algorithm_info("scanline").capabilities.rows_held));
    EXPECT_GT(f.stats.get("rows_held_max"), 0.0);
    EXPECT_EQ(f.stats.get("pixels_covered"), whole.stats.get("pixels_covered"));
  }
}

TEST(Scanline, StreamingIsRefusedByAlgorithmsThatCannot) {
  const Scene s = default_scene();
  RenderOptions o;
  o.rows = [](const FrameRow&) {};
  const std::string e =
      test::error_of([&] { test::render_with("zbuffer", s, test::framed(s, 32, 24), o); });
  test::expect_contains(e, "zbuffer does not stream rows (algorithms that do: scanline)");
}

TEST(Scanline, StreamedFramesAreCheckedAsRowsNotPixels) {
  const AlgorithmInfo& info = algorithm_info("scanline");
  // 60000 x 60000 is more pixels than an int32 index reaches: refused whole, fine streamed.
  EXPECT_NE(test::error_of([&] { check_frame_size(info, 60000, 60000, uint64_t(1) << 40); }), "");
  check_frame_size(info, 60000, 60000, uint64_t(1) << 30, true);
  test::expect_contains(
      test::error_of([&] { check_frame_size(info, 60000, 60000, uint64_t(1) << 20, true); }),
      "rows streamed");
}

class ScanlineExplain : public test::ScratchDirTest {};

TEST_F(ScanlineExplain, TheRowsSpansTablesAndCoherence) {
  const Scene s = default_scene();
  RenderOptions o;
  o.explain_dir = dir_.string();
  o.explain_row = 140;
  test::render_with("scanline", s, test::framed(s, 320, 240), o);
  for (const char* name : {"scanline_spans.png", "scanline_coherence.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir_ / name), 1000u) << name;
  }
  std::stringstream in;
  in << std::ifstream(dir_ / "scanline_row.txt").rdbuf();
  const std::string text = in.str();
  test::expect_contains(text, "scan line 140 of 240");
  test::expect_contains(text, "active triangles (");
  test::expect_contains(text, " IN ");
}

}  // namespace
}  // namespace vsd
