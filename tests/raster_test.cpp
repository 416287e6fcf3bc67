// The shared rasteriser: triangle setup (plane equations of window z), drawing order, tiles and
// bands, polygons, culling and guard-band clipping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include <hwy/targets.h>

#include "core/ray_generator.hpp"
#include "raster/rasterizer.hpp"
#include "raster/setup_simd.hpp"
#include "raster/triangle_setup.hpp"
#include "raster/vertex_simd.hpp"
#include "simd_targets.hpp"
#include "test_util.hpp"

namespace vsd {
namespace {

// Window z interpolated over a triangle far from the image origin is as precise as near it: the
// plane is anchored at the triangle, so its error does not grow with the distance from pixel (0,
// 0).
TEST(TriangleSetup, DepthPlaneIsAnchoredAtTheTriangle) {
  const View v = test::pixel_view(32768, 8);
  const glm::dmat4 mvp =
      projection_matrix(v.camera, double(v.width) / v.height) * view_matrix(v.camera);
  const Viewport vp(v, false);
  // A steep triangle three pixels wide near x = 30000: window z runs from ~0 to ~0.8.
  const glm::dvec3 world[3] = {{30000.3, -1.2, 8.9}, {30003.1, -6.7, -70.0}, {30001.7, -7.4, 2.0}};
  glm::dvec4 clip[3];
  long double sx[3], sy[3], sz[3];
  for (int i = 0; i < 3; ++i) {
    clip[i] = mvp * glm::dvec4(world[i], 1.0);
    // The snapped screen vertex, as setup computes it (1/256 pixel, y down).
    const double x = (clip[i].x / clip[i].w * 0.5 + 0.5) * v.width;
    const double y = (0.5 - clip[i].y / clip[i].w * 0.5) * v.height;
    sx[i] = std::round(x * kSubpixel) / (long double)kSubpixel;
    sy[i] = std::round(y * kSubpixel) / (long double)kSubpixel;
    sz[i] = clip[i].z / clip[i].w * 0.5 + 0.5;
  }
  RasterTriangles out;
  SetupCounts counts;
  setup_triangle(vp, clip, 0, out, counts);
  ASSERT_EQ(out.size(), 1u);
  const RasterTriangle& t = out[0];
  double worst = 0;
  int pixels = 0;
  for (int y = t.ymin; y <= t.ymax; ++y) {
    for (int x = t.xmin; x <= t.xmax; ++x) {
      // The plane through the snapped vertices at the pixel centre, in long double.
      const long double px = x + 0.5L, py = y + 0.5L;
      const long double d = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
      const long double b1 = ((px - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (py - sy[0])) / d;
      const long double b2 = ((sx[1] - sx[0]) * (py - sy[0]) - (px - sx[0]) * (sy[1] - sy[0])) / d;
      const long double exact = sz[0] + b1 * (sz[1] - sz[0]) + b2 * (sz[2] - sz[0]);
      worst = std::max(worst, double(std::fabs((long double)t.z_at(x, y) - exact)));
      ++pixels;
    }
  }
  ASSERT_GT(pixels, 4);
  EXPECT_LT(worst, 1e-14);
}

// Viewport::depth_key gives, for a view-axis depth, the key a triangle facing the eye at that
// depth interpolates: in perspective and orthographic, window z and reversed.
TEST(TriangleSetup, DepthKeyOfADepthIsTheKeyATriangleThereInterpolates) {
  for (const Projection proj : {Projection::kPerspective, Projection::kOrthographic}) {
    for (const bool reversed : {false, true}) {
      View v;
      v.width = v.height = 16;
      v.camera.projection = proj;
      v.camera.eye = {0, 0, 0};
      v.camera.target = {0, 0, -1};
      v.camera.near = 0.5, v.camera.far = 40;
      const glm::dmat4 mvp = projection_matrix(v.camera, 1.0) * view_matrix(v.camera);
      const Viewport vp(v, reversed);
      EXPECT_NEAR(vp.depth_key(0.5), reversed ? 1.0 : 0.0, 1e-15);
      EXPECT_NEAR(vp.depth_key(40), reversed ? 0.0 : 1.0, 1e-15);
      for (const double d : {0.7, 3.0, 17.0, 39.0}) {
        const double h = proj == Projection::kPerspective ? d : 1.0;  // covers the picture
        const glm::dvec3 world[3] = {
            {-2 * h, -2 * h, -d}, {3 * h, -2 * h, -d}, {-2 * h, 3 * h, -d}};
        glm::dvec4 clip[3];
        for (int k = 0; k < 3; ++k) clip[k] = mvp * glm::dvec4(world[k], 1.0);
        RasterTriangles out;
        SetupCounts counts;
        setup_triangle(vp, clip, 0, out, counts);
        ASSERT_FALSE(out.empty());
        const RasterTriangle& t = out[0];
        SCOPED_TRACE(std::to_string(d) + (reversed ? " reversed" : "") +
                     (proj == Projection::kPerspective ? " perspective" : " ortho"));
        EXPECT_NEAR(t.z_at(t.xmin, t.ymin), vp.depth_key(d), 1e-12);
      }
    }
  }
}

// What the shared rasteriser visits: every covered pixel of every primitive, per tile in drawing
// order; a painter that keeps the last fragment of each pixel.
struct Painted {
  std::vector<int32_t> prim;        // the last primitive drawn at each pixel, -1 for none
  std::vector<uint32_t> fragments;  // fragments per pixel
};

Painted paint(const View& v, const RasterInput& in, int tile_w, int tile_h) {
  Rasterizer r;
  r.setup(v, in, tile_w, tile_h);
  Painted p{std::vector<int32_t>(size_t(v.width) * v.height, -1),
            std::vector<uint32_t>(size_t(v.width) * v.height, 0)};
  for (int t = 0; t < r.tiles(); ++t) {
    r.for_each_triangle(t, [&](const RasterTriangle& tri) {
      Rasterizer::for_each_span(tri, r.tile(t), [&](int y, int x0, int x1) {
        for (int x = x0; x <= x1; ++x) {
          p.prim[size_t(y) * v.width + x] = int32_t(tri.prim);
          ++p.fragments[size_t(y) * v.width + x];
        }
      });
    });
  }
  return p;
}

// Vertices in pixel coordinates (test::pixel_view's world) for a RasterInput.
std::vector<glm::vec3> pixels_to_world(std::initializer_list<glm::vec2> pixels) {
  std::vector<glm::vec3> w;
  for (const glm::vec2& p : pixels) w.emplace_back(p.x, -p.y, 0.0f);
  return w;
}

// The per-vertex stage in SIMD gives project_vertex's clip position, outcode, view-axis depth and
// (where the outcode is 0) projection bit for bit, on every target and every kind of view: vertices
// inside, behind the eye, on and beyond every plane, far outside the guard band, and counts that
// leave a tail shorter than a vector.
TEST(Rasterizer, SimdVerticesEqualProjectVertexOnEveryTarget) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<glm::vec3> positions;
  for (int i = 0; i < 3000; ++i) {
    const float scale = i % 7 == 0 ? 1e6f : (i % 5 == 0 ? 40.0f : 3.0f);
    positions.emplace_back(unit(rng) * scale, unit(rng) * scale, unit(rng) * scale);
  }
  positions.emplace_back(0.0f, 0.0f, 5.0f);  // at the eye
  positions.emplace_back(0.0f, 0.0f, 4.9f);  // on the near plane's side
  std::vector<View> views;
  for (const bool ortho : {false, true}) {
    View v = test::pixel_view(1920, 1080);
    v.camera.eye = {0, 0, 5}, v.camera.target = {0, 0, 0}, v.camera.up = {0, 1, 0};
    v.camera.near = 0.1, v.camera.far = 20;
    v.camera.projection = ortho ? Projection::kOrthographic : Projection::kPerspective;
    v.camera.ortho = 2.5, v.camera.fovy = 50;
    views.push_back(v);
  }
  size_t inside = 0, outside = 0;
  for (const View& v : views) {
    const glm::dmat4 mvp =
        projection_matrix(v.camera, double(v.width) / v.height) * view_matrix(v.camera);
    for (const bool reversed : {false, true}) {
      const Viewport vp(v, reversed);
      for (const size_t n : {positions.size(), positions.size() - 5, size_t{3}}) {
        const std::span<const glm::vec3> in(positions.data(), n);
        std::vector<glm::dvec4> clip(n);
        std::vector<uint8_t> code(n);
        std::vector<ScreenVertex> screen(n);
        for (size_t i = 0; i < n; ++i) project_vertex(vp, mvp, in[i], clip[i], code[i], screen[i]);
        for (size_t i = 0; i < n; ++i) (code[i] ? outside : inside) += 1;
        for (const auto& [name, target] : test::simd_targets()) {
          SCOPED_TRACE(name);
          hwy::SetSupportedTargetsForTest(target);
          std::vector<glm::dvec4> got_clip(n, glm::dvec4(7.0));
          std::vector<uint8_t> got_code(n, 0xee);
          std::vector<ScreenVertex> got_screen(n);
          project_vertices_simd(vp, mvp, in, got_clip.data(), got_code.data(), got_screen.data());
          for (size_t i = 0; i < n; ++i) {
            ASSERT_EQ(std::memcmp(&got_clip[i], &clip[i], sizeof(glm::dvec4)), 0) << i;
            ASSERT_EQ(got_code[i], code[i]) << i;
            ASSERT_EQ(std::memcmp(&got_screen[i].depth, &screen[i].depth, sizeof(double)), 0);
            if (code[i]) continue;
            ASSERT_EQ(got_screen[i].x, screen[i].x) << i;
            ASSERT_EQ(got_screen[i].y, screen[i].y) << i;
            ASSERT_EQ(std::memcmp(&got_screen[i].z, &screen[i].z, sizeof(double)), 0) << i;
          }
          // Without clip-space positions (the rasteriser's call): the rest is the same.
          std::vector<ScreenVertex> alone(n);
          std::vector<uint8_t> alone_code(n, 0xee);
          project_vertices_simd(vp, mvp, in, nullptr, alone_code.data(), alone.data());
          ASSERT_EQ(alone_code, code);
          for (size_t i = 0; i < n; ++i) {
            if (code[i]) continue;
            ASSERT_EQ(std::memcmp(&alone[i], &got_screen[i], sizeof(ScreenVertex)), 0) << i;
          }
        }
        hwy::SetSupportedTargetsForTest(0);
      }
    }
  }
  EXPECT_GT(inside, 1000u);
  EXPECT_GT(outside, 1000u);
}

// The SIMD set-up (raster/setup_simd) gives setup_projected_triangle's records and counts bit for
// bit, on every instruction set this CPU runs: triangles on the picture and far out in the guard
// band, of either winding, with no area, covering no pixel centre, with corners on pixel centres
// and horizontal edges (the top-left rule), in batches of every length.
TEST(Rasterizer, SimdSetupEqualsSetupProjectedTriangleOnEveryTarget) {
  const int w = 1920, h = 1080;
  const View v = test::pixel_view(w, h);
  std::mt19937 rng(11);
  constexpr int32_t kSub = int32_t(kSubpixel), band = int32_t(kGuardBandPixels) * kSub;
  std::uniform_int_distribution<int32_t> far_x(-band, w * kSub + band),
      far_y(-band, h * kSub + band), near_x(0, w * kSub), near_y(0, h * kSub),
      small(-3 * kSub, 3 * kSub), centre(0, 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ScreenVertex> screen;
  for (int i = 0; i < 3000; ++i) {
    const int kind = i % 6;
    ScreenVertex s0;
    s0.x = kind == 0 ? far_x(rng) : near_x(rng), s0.y = kind == 0 ? far_y(rng) : near_y(rng);
    s0.z = unit(rng), s0.depth = 1 + unit(rng);
    ScreenVertex s1 = s0, s2 = s0;
    s1.z = unit(rng), s2.z = unit(rng);
    if (kind == 0) {  // big, reaching into the guard band
      s1.x = far_x(rng), s1.y = far_y(rng), s2.x = far_x(rng), s2.y = far_y(rng);
    } else if (kind == 1) {  // corners on pixel centres, a horizontal edge
      s0.x = s0.x / kSub * kSub + kSub / 2, s0.y = s0.y / kSub * kSub + kSub / 2;
      s1.x = s0.x + centre(rng) * kSub, s1.y = s0.y;
      s2.x = s0.x + centre(rng) * kSub, s2.y = s0.y + (centre(rng) - 3) * kSub;
    } else if (kind == 2) {  // collinear: no area
      const int32_t dx = small(rng), dy = small(rng);
      s1.x = s0.x + dx, s1.y = s0.y + dy, s2.x = s0.x + 2 * dx, s2.y = s0.y + 2 * dy;
    } else {  // small, most covering a few centres or none
      s1.x = s0.x + small(rng), s1.y = s0.y + small(rng);
      s2.x = s0.x + small(rng) * (kind == 5 ? 8 : 1), s2.y = s0.y + small(rng);
    }
    screen.insert(screen.end(), {s0, s1, s2});
  }
  const size_t n = screen.size() / 3;
  SetupCounts want_counts[2];
  for (const bool area : {false, true}) {
    const Viewport vp(v, true, area);
    RasterTriangles want;
    SetupCounts& wc = want_counts[area];
    for (uint32_t t = 0; t < n; ++t) {
      const ScreenVertex s3[3] = {screen[3 * t], screen[3 * t + 1], screen[3 * t + 2]};
      setup_projected_triangle(vp, s3, t * 5 + 2, want, wc);
    }
    for (const auto& [name, target] : test::simd_targets()) {
      SCOPED_TRACE(name + (area ? " area bounds" : ""));
      hwy::SetSupportedTargetsForTest(target);
      for (size_t length = 1; length <= SetupBatch::kSize; length += 3) {
        RasterTriangles got;
        SetupCounts gc;
        SetupBatch batch;
        for (uint32_t t = 0; t < n; ++t) {
          batch.add(3 * t, 3 * t + 1, 3 * t + 2, t * 5 + 2);
          if (batch.n == length) setup_projected_triangles_simd(vp, screen.data(), batch, got, gc);
        }
        setup_projected_triangles_simd(vp, screen.data(), batch, got, gc);
        ASSERT_EQ(got.size(), want.size()) << length;
        EXPECT_EQ(gc.rasterized, wc.rasterized);
        EXPECT_EQ(gc.degenerate, wc.degenerate);
        for (size_t i = 0; i < want.size(); ++i) {
          const RasterTriangle &g = got[i], &e = want[i];
          for (int k = 0; k < 3; ++k) {
            ASSERT_EQ(g.ea[k], e.ea[k]) << i;
            ASSERT_EQ(g.eb[k], e.eb[k]) << i;
            ASSERT_EQ(g.ec[k], e.ec[k]) << i;
          }
          ASSERT_EQ(g.xmin, e.xmin) << i;
          ASSERT_EQ(g.xmax, e.xmax) << i;
          ASSERT_EQ(g.ymin, e.ymin) << i;
          ASSERT_EQ(g.ymax, e.ymax) << i;
          ASSERT_EQ(std::memcmp(&g.z, &e.z, sizeof(PixelPlane)), 0) << i;
          ASSERT_EQ(std::memcmp(&g.z_min, &e.z_min, sizeof(float)), 0) << i;
          // No covered pixel's key is below it (checked at the corners of the bounds it covers).
          for (const int64_t x : {e.xmin, e.xmax}) {
            for (const int64_t y : {e.ymin, e.ymax}) {
              bool inside = true;
              for (int k = 0; k < 3; ++k) inside &= e.edge_at(k, int(x), int(y)) >= 0;
              if (inside) {
                ASSERT_LE(double(e.z_min), e.z_at(int(x), int(y))) << i;
              }
            }
          }
          ASSERT_EQ(g.prim, e.prim) << i;
        }
      }
    }
    hwy::SetSupportedTargetsForTest(0);
    // Every kind of triangle is there: kept, dropped for no area and for covering no centre.
    EXPECT_GT(wc.rasterized, n / 4);
    EXPECT_GT(wc.degenerate, n / 6);
  }
  EXPECT_GT(want_counts[0].degenerate, want_counts[1].degenerate);  // area bounds keep more
}

TEST(Rasterizer, DrawsInTheGivenOrderInEveryTile) {
  const View v = test::pixel_view(40, 30);
  // Two big overlapping triangles and a pentagon over both.
  const std::vector<glm::vec3> pos = pixels_to_world({{1, 1},
                                                      {39, 2},
                                                      {3, 29},
                                                      {38, 28},
                                                      {2, 27},
                                                      {37, 1},  // two triangles
                                                      {10, 5},
                                                      {30, 6},
                                                      {34, 18},
                                                      {20, 27},
                                                      {6, 17}});  // a pentagon
  const std::vector<uint32_t> corners = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<uint32_t> offsets = {0, 3, 6, 11};
  const std::vector<int32_t> face = {0, 1, 2};
  for (const std::vector<uint32_t>& order :
       {std::vector<uint32_t>{0, 1, 2}, {2, 1, 0}, {1, 2, 0}}) {
    const RasterInput in{pos, corners, offsets, order, face, {}};
    const Painted bands = paint(v, in, 40, 4), tiles = paint(v, in, 8, 8), one = paint(v, in, 1, 1);
    EXPECT_EQ(bands.prim, tiles.prim);
    EXPECT_EQ(bands.prim, one.prim);
    EXPECT_EQ(bands.fragments, tiles.fragments);
    // The pentagon's centre pixel: painted by whichever of the three comes last.
    EXPECT_EQ(bands.prim[size_t(15) * 40 + 20], int32_t(order.back()));
  }
}

// Binning small triangles, many of them over two bands (or two tiles of a column, the binning's
// branch-free path), keeps each tile's drawing order and every fragment: bands and 2-D tiles
// paint what one tile over the whole picture paints.
TEST(Rasterizer, SmallTrianglesOverTwoTilesKeepTheirOrderInEach) {
  const int w = 64, h = 48;
  const View v = test::pixel_view(w, h);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> x(0, float(w)), y(0, float(h)), d(-3.0f, 3.0f);
  std::vector<glm::vec3> pos;
  for (int t = 0; t < 3000; ++t) {
    const float cx = x(rng), cy = y(rng);
    const auto more =
        pixels_to_world({{cx, cy}, {cx + d(rng), cy + d(rng)}, {cx + d(rng), cy + d(rng)}});
    pos.insert(pos.end(), more.begin(), more.end());
  }
  std::vector<uint32_t> corners(pos.size());
  std::iota(corners.begin(), corners.end(), 0u);
  std::vector<int32_t> face(pos.size() / 3);
  std::iota(face.begin(), face.end(), 0);
  const RasterInput in{pos, corners, {}, {}, face, {}};
  // Triangles over two bands of 4 lines: the path under test is taken.
  Rasterizer bands;
  bands.setup(v, in, w, 4);
  size_t crossing = 0;
  for (int t = 0; t < bands.tiles(); ++t) {
    bands.for_each_triangle(t, [&](const RasterTriangle& tri) {
      crossing += tri.ymin / 4 == t && tri.ymax / 4 == t + 1;
    });
  }
  ASSERT_GT(crossing, 300u);
  const Painted whole = paint(v, in, w, h);
  for (const auto& [tw, th] : {std::pair{w, 4}, std::pair{8, 8}, std::pair{16, 2}}) {
    SCOPED_TRACE(std::to_string(tw) + " x " + std::to_string(th));
    const Painted p = paint(v, in, tw, th);
    EXPECT_EQ(p.prim, whole.prim);
    EXPECT_EQ(p.fragments, whole.fragments);
  }
}

TEST(Rasterizer, APolygonIsFannedWithoutDoubleCoverage) {
  const View v = test::pixel_view(40, 30);
  const std::vector<glm::vec3> pos =
      pixels_to_world({{10.5f, 5.5f}, {30, 6}, {34.5f, 18.5f}, {20, 27}, {6, 17}});
  const std::vector<uint32_t> corners = {0, 1, 2, 3, 4};
  const std::vector<uint32_t> offsets = {0, 5};
  const std::vector<int32_t> face = {7};
  const Painted p = paint(v, {pos, corners, offsets, {}, face, {}}, 16, 16);
  size_t covered = 0;
  for (uint32_t n : p.fragments) {
    EXPECT_LE(n, 1u);
    covered += n;
  }
  EXPECT_GT(covered, 250u);  // about its area (about 362 pixels)
  EXPECT_LT(covered, 480u);
}

TEST(Rasterizer, SkipsPrimitivesOfFacesNotDrawn) {
  const View v = test::pixel_view(20, 20);
  const std::vector<glm::vec3> pos = pixels_to_world({{1, 1}, {19, 1}, {1, 19}, {19, 19}});
  const std::vector<uint32_t> corners = {0, 2, 1, 1, 2, 3};
  const std::vector<int32_t> face = {0, 1};
  const std::vector<uint8_t> drawn = {1, 0};
  const Painted p = paint(v, {pos, corners, {}, {}, face, drawn}, 20, 16);
  for (int32_t prim : p.prim) EXPECT_NE(prim, 1);
  EXPECT_EQ(p.prim[size_t(2) * 20 + 2], 0);
}

// Guard-band clipping: a triangle whose corners lie a billion pixels outside the image (so far
// that its unclipped edge functions would overflow 64 bits) and behind the eye is cut to the guard
// band, and inside the image it covers exactly the pixel centres on the inner side of its one edge
// that crosses the picture.
TEST(Rasterizer, GuardBandClippingKeepsExactCoverage) {
  View v;
  v.width = 64;
  v.height = 48;
  v.camera.eye = {0, 0, 0};
  v.camera.target = {0, 0, -1};
  v.camera.fovy = 60;
  v.camera.near = 0.1;
  v.camera.far = 1e12;
  // The crossing edge runs from a to b at depth 10, through the picture; c is far away, above the
  // eye and behind it.
  const std::vector<glm::vec3> pos = {
      {-1e8f, -3e7f + 4, -10}, {1e8f, 3e7f + 4, -10}, {0, 2e9f, 50}};
  const glm::dvec3 a(pos[0]), b(pos[1]), c(pos[2]);
  const std::vector<uint32_t> corners = {0, 1, 2};
  const std::vector<int32_t> face = {0};
  const Painted p = paint(v, {pos, corners, {}, {}, face, {}}, 64, 16);
  // The edge's image line: where the plane through the eye, a and b meets the image plane.
  const glm::dvec3 n = glm::cross(a, b);  // the eye is at the origin
  const RayGenerator rays(v);
  size_t inside = 0, wrong = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const glm::dvec3 d = rays.at(x + 0.5, y + 0.5).direction;
      const double side = glm::dot(n, d) / glm::length(n) / glm::length(d);
      if (std::fabs(side) < 1e-4) continue;  // within snapping of the edge
      const bool expected = (side > 0) == (glm::dot(n, c) > 0);
      inside += expected;
      wrong += expected != (p.fragments[size_t(y) * v.width + x] == 1);
    }
  }
  EXPECT_GT(inside, 400u);
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace vsd
