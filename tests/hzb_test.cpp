// The hierarchical z-buffer (algorithms/hzb): its frames equal the z-buffer's bit for bit, what a
// wall hides is culled, and the z-pyramid (raster/z_pyramid) never calls a rectangle hidden where
// a pixel is as near as the key.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "explain/legend.hpp"
#include "png_util.hpp"
#include "raster/z_pyramid.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

// The views each scene is checked from: framed, closer (the mesh over the picture's edges), from
// inside its bounds (faces across the near plane and behind the eye), orthographic.
std::vector<View> views_of(const Scene& s, int w, int h) {
  View framed = test::framed(s, w, h);
  View closer = framed;
  closer.camera.eye = closer.camera.target + (closer.camera.eye - closer.camera.target) * 0.4;
  View inside = framed;
  const Bounds b = s.bounds();
  inside.camera.eye = b.center() + (b.max - b.center()) * glm::dvec3(0.1, 0.3, 0.6);
  inside.camera.target = b.center() - (b.max - b.center()) * glm::dvec3(0.2, 0.0, 0.5);
  inside.camera.near = b.radius() * 0.02;
  inside.camera.far = b.radius() * 4;
  View ortho = framed;
  ortho.camera.projection = Projection::kOrthographic;
  return {framed, closer, inside, ortho};
}

// hzb's frame is the z-buffer's, face ids and depth bit for bit, with and without culling;
// returns the share of triangles it culled over the views.
double expect_zbuffer_frames(const std::string& name, const Scene& s,
                             const std::vector<View>& views) {
  auto zb = make_algorithm("zbuffer"), hzb = make_algorithm("hzb");
  zb->build(s);
  hzb->build(s);
  double culled = 0;
  int frames = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    for (const CullMode cull : {CullMode::kNone, CullMode::kBack}) {
      SCOPED_TRACE(name + " view " + std::to_string(i) +
                   (cull == CullMode::kBack ? " culled" : ""));
      RenderOptions o;
      o.cull = cull;
      const Frame want = zb->render(views[i], o), got = hzb->render(views[i], o);
      EXPECT_EQ(got.face, want.face);
      EXPECT_EQ(std::memcmp(got.depth.data(), want.depth.data(), want.depth.size() * sizeof(float)),
                0);
      EXPECT_EQ(got.stats.get("pixels_covered"), want.stats.get("pixels_covered"));
      culled += got.stats.get("culled_share"), ++frames;
    }
  }
  return culled / frames;
}

TEST(Hzb, FramesEqualTheZBuffersOnRealMeshes) {
  for (const char* mesh : {"armadillo.off", "ChineseDragon-10kv.off", "bunny00.off", "fandisk.off",
                           "elephant.off", "cow.off"}) {
    const std::string path = std::string(VSD_MESH_DIR) + "/" + mesh;
    ASSERT_TRUE(std::filesystem::exists(path)) << "run `make deps` to fetch CGAL's meshes";
    const Scene s = load_scene(path);
    expect_zbuffer_frames(mesh, s, views_of(s, 320, 240));
  }
}

// A wall before a grid of boxes (hidden), boxes beside it (seen), the same face twice (a tie the
// z-buffer breaks by drawing order) and faces seen edge-on.
Scene wall_and_boxes() {
  Scene s;
  test::MeshBuilder wall;
  const uint32_t a = wall.vertex(-6, -4, 0), b = wall.vertex(6, -4, 0), c = wall.vertex(6, 4, 0),
                 d = wall.vertex(-6, 4, 0);
  wall.face({a, b, c, d});
  wall.face({a, b, c, d});
  test::add_mesh_object(s, wall.mesh);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      const glm::vec3 lo(-5.5f + 0.55f * float(i), -3.5f + 0.35f * float(j),
                         -4.0f - 0.3f * float(i));
      test::add_mesh_object(s, test::box_mesh(lo, lo + glm::vec3(0.3f)));
    }
  }
  for (int k = 0; k < 4; ++k) {  // beside the wall, partly in view
    const glm::vec3 lo(7.0f + float(k), -1.0f, -2.0f * float(k));
    test::add_mesh_object(s, test::box_mesh(lo, lo + glm::vec3(0.8f)));
  }
  test::MeshBuilder edge;  // in planes through the eye: seen edge-on
  for (int k = 0; k < 50; ++k) {
    const double x = -5 + 0.2 * k;
    edge.face({edge.vertex(x, -5, 2), edge.vertex(x, 5, 2), edge.vertex(x * 0.9, 0, 1)});
  }
  test::add_mesh_object(s, edge.mesh);
  return s;
}

View facing_the_wall(int w, int h) {
  View v;
  v.width = w, v.height = h;
  v.camera.eye = {0, 0, 12};
  v.camera.target = {0, 0, 0};
  v.camera.near = 0.5;
  v.camera.far = 100;
  return v;
}

TEST(Hzb, CullsWhatTheWallHidesAndDrawsTheZBuffersFrame) {
  const Scene s = wall_and_boxes();
  View oblique = facing_the_wall(400, 300);
  oblique.camera.eye = {9, 3, 10};
  expect_zbuffer_frames("wall", s, {facing_the_wall(400, 300), oblique});
  auto hzb = make_algorithm("hzb");
  hzb->build(s);
  const Frame f = hzb->render(facing_the_wall(400, 300), {});
  // 400 boxes of 12 triangles behind the wall: nearly all culled before they are set up.
  EXPECT_GE(f.stats.get("triangles_culled_occluded"), 0.9 * 400 * 12) << f.stats.get("batches");
  EXPECT_LT(f.stats.get("triangles_drawn"), 0.15 * f.stats.get("triangles"));
}

// Temporal coherence: after a frame of the same view, the last frame's winners are drawn first and
// no more triangles than the first frame's; with it off, or after another view, the frame is the
// same.
TEST(Hzb, TheLastFramesTrianglesFirstChangeNothingButTheWork) {
  const Scene s = wall_and_boxes();
  View oblique = facing_the_wall(400, 300);
  oblique.camera.eye = {9, 3, 10};
  auto zb = make_algorithm("zbuffer"), hzb = make_algorithm("hzb");
  zb->build(s);
  hzb->build(s);
  RenderOptions off;
  off.params["coherence"] = "off";
  const Frame first = hzb->render(facing_the_wall(400, 300), {});
  EXPECT_EQ(first.stats.get("triangles_from_previous_frame"), 0);
  for (const View& v : {facing_the_wall(400, 300), oblique, oblique, facing_the_wall(400, 300)}) {
    const Frame want = zb->render(v, {}), on = hzb->render(v, {}), cold = hzb->render(v, off);
    EXPECT_EQ(on.face, want.face);
    EXPECT_EQ(cold.face, want.face);
    EXPECT_EQ(std::memcmp(on.depth.data(), want.depth.data(), want.depth.size() * sizeof(float)),
              0);
    EXPECT_GT(on.stats.get("triangles_from_previous_frame"), 0);
    EXPECT_EQ(cold.stats.get("triangles_from_previous_frame"), 0);
  }
  const Frame again = hzb->render(facing_the_wall(400, 300), {});
  EXPECT_LE(again.stats.get("triangles_drawn"), first.stats.get("triangles_drawn"));
}

// --explain: culled.png is hot only where something was drawn (the pyramid culls nothing over a
// pixel still clear), over a good part of the wall; pyramid.png has the picture's size.
class HzbExplain : public test::ScratchDirTest {};

TEST_F(HzbExplain, CulledBoxesLieBehindWhatWasDrawn) {
  const Scene s = wall_and_boxes();
  const View v = facing_the_wall(160, 120);
  RenderOptions o;
  o.explain_dir = dir_.string();
  const Frame f = test::render_with("hzb", s, v, o);
  const int top = explain_header_height(160);
  const test::Png culled = test::read_png(dir_ / "culled.png");
  ASSERT_EQ(culled.width, 160);
  const Rgba8 none = culled.color[size_t(top) * 160];  // the corner: no box culled there
  int hot = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      const Rgba8 c = culled.color[size_t(top + y) * 160 + size_t(x)];
      if (c.r == none.r && c.g == none.g && c.b == none.b) continue;
      ++hot;
      const int32_t face = f.face[f.pixel(x, y)];
      ASSERT_GE(face, 0) << x << "," << y;  // something nearer hides what was culled
    }
  }
  EXPECT_GT(hot, 160 * 120 / 10);
  EXPECT_EQ(test::read_png(dir_ / "pyramid.png").width, 160);
}

// The set-up counts are every batch's, not the last one's: each triangle drawn is rasterised
// (in one piece or more), rejected or degenerate.
TEST(Hzb, SetUpCountsCoverEveryBatch) {
  const Scene s = default_scene();
  auto hzb = make_algorithm("hzb");
  hzb->build(s);
  const Frame f = hzb->render(test::framed(s, 320, 240), {});
  ASSERT_GT(f.stats.get("batches"), 1);
  EXPECT_GE(f.stats.get("triangles_rasterized") + f.stats.get("triangles_rejected") +
                f.stats.get("triangles_degenerate"),
            f.stats.get("triangles_drawn"));
}

TEST(Hzb, FramesEqualTheZBuffersOnTheDefaultScene) {
  const Scene s = default_scene();
  expect_zbuffer_frames("default scene", s, views_of(s, 320, 240));
}

// A random depth buffer of patches (some pixels still clear), its pyramid built and then updated
// in parts: occluded() is never true for a rectangle holding a pixel at or nearer than the key,
// exact for single pixels, and true often enough that the test means something.
TEST(ZPyramid, NeverCallsARectangleHiddenWhereAPixelIsAsNear) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{100, 70}, std::pair{64, 64}, std::pair{1, 33}}) {
    std::vector<float> depth(size_t(w) * size_t(h));
    for (float& d : depth) d = u(rng) < 0.03f ? -std::numeric_limits<float>::infinity() : u(rng);
    ZPyramid p;
    p.reset(depth.data(), w, h);
    // In two halves, the second's update after it was written.
    p.update(0, 0, w / 2, h);
    p.update(w / 2, 0, w, h);
    ZPyramid whole;
    whole.reset(depth.data(), w, h);
    whole.update(0, 0, w, h);
    for (int l = 0; l <= p.levels(); ++l) {
      for (int y = 0; y < p.height(l); ++y) {
        for (int x = 0; x < p.width(l); ++x) ASSERT_EQ(p.at(l, x, y), whole.at(l, x, y));
      }
    }
    int hidden = 0;
    for (int n = 0; n < 4000; ++n) {
      const int x0 = int(u(rng) * float(w)), y0 = int(u(rng) * float(h));
      const int x1 = std::min(w - 1, x0 + int(u(rng) * u(rng) * float(w)));
      const int y1 = std::min(h - 1, y0 + int(u(rng) * u(rng) * float(h)));
      const float key = u(rng) * 0.2f - 0.05f;
      float farthest = std::numeric_limits<float>::infinity();
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) farthest = std::min(farthest, depth[size_t(y) * w + x]);
      }
      const bool occluded = p.occluded(x0, y0, x1, y1, key);
      if (occluded) {
        ASSERT_GT(farthest, key) << x0 << "," << y0 << " .. " << x1 << "," << y1;
      }
      if (x0 == x1 && y0 == y1) {
        ASSERT_EQ(occluded, farthest > key);
      }
      hidden += occluded;
    }
    EXPECT_GT(hidden, 200) << w << "x" << h;
  }
}

}  // namespace
}  // namespace vsd
