// The occlusion-query API (vsd/occlusion.hpp): kExact's answers are the z-buffer's, sample for
// sample (a box is visible exactly when the z-buffer, drawing it before the occluders, shows a
// pixel of it); kFast never calls occluded what kExact calls visible, and its buffer is never
// nearer than the exact one; bad input is a vsd::Error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "explain/legend.hpp"
#include "png_util.hpp"
#include "simd_targets.hpp"
#include "test_util.hpp"
#include "vsd/occlusion.hpp"

namespace vsd {
namespace {

struct Occluders {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

// `n` random triangles of 0.1 to `largest` across in the cube [-1, 1]^3.
Occluders random_occluders(std::mt19937& rng, int n, float largest = 0.6f) {
  std::uniform_real_distribution<float> at(-1, 1), size(0.1f, largest), unit(-1, 1);
  Occluders o;
  for (int t = 0; t < n; ++t) {
    const glm::vec3 c(at(rng), at(rng), at(rng));
    const float s = size(rng);
    for (int k = 0; k < 3; ++k) {
      o.indices.push_back(uint32_t(o.positions.size()));
      o.positions.push_back(c + s * glm::vec3(unit(rng), unit(rng), unit(rng)));
    }
  }
  return o;
}

// A view of the cube from a random direction, perspective or orthographic, at times from inside.
View random_view(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<double> unit(-1, 1), dist(0.8, 4.0);
  View v;
  v.width = w, v.height = h;
  glm::dvec3 dir(unit(rng), unit(rng), unit(rng));
  if (glm::length(dir) < 0.1) dir = {0, 0, 1};
  v.camera.eye = glm::normalize(dir) * dist(rng);
  v.camera.target = glm::dvec3(unit(rng), unit(rng), unit(rng)) * 0.3;
  v.camera.near = 0.05;
  v.camera.far = 20;
  v.camera.fovy = 50;
  if (unit(rng) > 0.6) {
    v.camera.projection = Projection::kOrthographic;
    v.camera.ortho = 1.2;
  }
  return v;
}

// The box's faces as quads in the order the culler draws them: for each axis, the face at its
// low then high side, corners (lo u, lo v), (hi u, lo v), (hi u, hi v), (lo u, hi v) with
// u, v the next axes — fanned from the first corner, the same triangles, the same keys.
Mesh box_quads(const glm::vec3& lo, const glm::vec3& hi) {
  Mesh m;
  const glm::vec3 c[2] = {lo, hi};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const uint32_t first = uint32_t(m.positions.size());
      for (int k = 0; k < 4; ++k) {
        glm::vec3 q;
        q[axis] = c[side][axis];
        q[u] = c[k == 1 || k == 2][u];
        q[v] = c[k >= 2][v];
        m.positions.push_back(q);
      }
      m.add_face({first, first + 1, first + 2, first + 3});
    }
  }
  return m;
}

Mesh occluder_mesh(const Occluders& o) {
  Mesh m;
  m.positions = o.positions;
  for (size_t i = 0; i < o.indices.size(); i += 3)
    m.add_face({o.indices[i], o.indices[i + 1], o.indices[i + 2]});
  return m;
}

// Whether the z-buffer, drawing the box's faces (ids 0 to 5) before the occluders, shows a pixel
// of the box; and whether the box alone covers any.
struct Truth {
  bool visible = false, covered = false;
};
Truth zbuffer_truth(const Occluders& occ, const glm::vec3& lo, const glm::vec3& hi,
                    const View& view) {
  Scene s;
  test::add_mesh_object(s, box_quads(lo, hi));
  test::add_mesh_object(s, occluder_mesh(occ));
  RenderOptions o;
  o.threads = 1;
  const Frame f = test::render_with("zbuffer", s, view, o);
  Truth t;
  for (const int32_t id : f.face) t.visible |= id >= 0 && id < 6;
  t.covered = t.visible;
  if (!t.visible) {
    Scene alone;
    test::add_mesh_object(alone, box_quads(lo, hi));
    for (const int32_t id : test::render_with("zbuffer", alone, view, o).face) t.covered |= id >= 0;
  }
  return t;
}

// How many of the box's corners lie at or before the near plane.
int corners_before_near(const View& v, const glm::vec3& lo, const glm::vec3& hi) {
  const CameraBasis b = camera_basis(v.camera);
  int n = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    n += glm::dot(p - v.camera.eye, b.forward) <= v.camera.near;
  }
  return n;
}

TEST(Occlusion, ExactBoxesAreTheZBuffersAnswerAndFastNeverHidesWhatExactShows) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> at(-1.4f, 1.4f), size(0.01f, 0.4f);
  int checked = 0, occluded = 0, fast_occluded = 0, false_visible = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const Occluders occ = random_occluders(rng, 150, 1.5f);
    const View view = random_view(rng, 96, 72);
    OcclusionCuller exact(view, OcclusionMode::kExact, 1), fast(view, OcclusionMode::kFast, 1);
    exact.render_occluders(occ.positions, occ.indices);
    fast.render_occluders(occ.positions, occ.indices);
    for (int b = 0; b < 60; ++b) {
      const glm::vec3 c(at(rng), at(rng), at(rng));
      const glm::vec3 half(size(rng), size(rng), size(rng));
      const glm::vec3 lo = c - half, hi = c + half;
      SCOPED_TRACE("scene " + std::to_string(scene) + " box " + std::to_string(b));
      const Occlusion e = exact.test_box({glm::dvec3(lo), glm::dvec3(hi)});
      const Occlusion f = fast.test_box({glm::dvec3(lo), glm::dvec3(hi)});
      if (const int before = corners_before_near(view, lo, hi); before > 0) {
        // Wholly before the near plane: culled by the view; across it: visible.
        const Occlusion want = before == 8 ? Occlusion::kViewCulled : Occlusion::kVisible;
        if (before < 8 && (e != want || f != want)) {
          // Across the near plane but beside the view volume is culled too.
          EXPECT_EQ(e, f);
          EXPECT_FALSE(zbuffer_truth(occ, lo, hi, view).covered);
        } else {
          EXPECT_EQ(e, want);
          EXPECT_EQ(f, want);
        }
        continue;
      }
      const Truth t = zbuffer_truth(occ, lo, hi, view);
      ++checked;
      EXPECT_EQ(e == Occlusion::kVisible, t.visible) << to_string(e);
      if (e == Occlusion::kViewCulled) {
        EXPECT_FALSE(t.covered);
      }
      // kFast: conservative, and view-culled only where kExact is.
      if (f == Occlusion::kOccluded) {
        EXPECT_FALSE(t.visible);
      }
      if (f == Occlusion::kViewCulled) {
        EXPECT_EQ(e, Occlusion::kViewCulled);
      }
      occluded += e == Occlusion::kOccluded;
      fast_occluded += f == Occlusion::kOccluded;
      false_visible += e == Occlusion::kOccluded && f == Occlusion::kVisible;
    }
  }
  // The test means something: a good share of each answer.
  EXPECT_GT(checked, 250);
  EXPECT_GT(occluded, checked / 10);
  EXPECT_GT(fast_occluded, occluded / 3);
  std::printf("%d boxes checked, %d occluded, %d by kFast\n", checked, occluded, fast_occluded);
  RecordProperty("fast_false_visible_of_occluded",
                 std::to_string(false_visible) + "/" + std::to_string(occluded));
}

TEST(Occlusion, ExactTrianglesAreTheZBuffersAnswer) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> at(-1.4f, 1.4f), unit(-1, 1), size(0.02f, 0.5f);
  int occluded = 0, checked = 0;
  for (int scene = 0; scene < 4; ++scene) {
    const Occluders occ = random_occluders(rng, 150);
    View view = random_view(rng, 80, 64);
    OcclusionCuller exact(view, OcclusionMode::kExact, 1), fast(view, OcclusionMode::kFast, 1);
    exact.render_occluders(occ.positions, occ.indices);
    fast.render_occluders(occ.positions, occ.indices);
    for (int q = 0; q < 40; ++q) {
      // Two triangles of a query, as a mesh with ids 0 and 1 drawn first.
      const glm::vec3 c(at(rng), at(rng), at(rng));
      const float s = size(rng);
      std::vector<glm::vec3> pos;
      for (int k = 0; k < 6; ++k) pos.push_back(c + s * glm::vec3(unit(rng), unit(rng), unit(rng)));
      const std::vector<uint32_t> idx = {0, 1, 2, 3, 4, 5};
      Scene sc;
      Mesh m;
      m.positions = pos;
      m.add_face({0, 1, 2});
      m.add_face({3, 4, 5});
      test::add_mesh_object(sc, m);
      test::add_mesh_object(sc, occluder_mesh(occ));
      RenderOptions o;
      o.threads = 1;
      bool shown = false;
      for (const int32_t id : test::render_with("zbuffer", sc, view, o).face)
        shown |= id == 0 || id == 1;
      const Occlusion e = exact.test_triangles(pos, idx), f = fast.test_triangles(pos, idx);
      SCOPED_TRACE("scene " + std::to_string(scene) + " query " + std::to_string(q));
      EXPECT_EQ(e == Occlusion::kVisible, shown) << to_string(e);
      if (f == Occlusion::kOccluded) {
        EXPECT_FALSE(shown);
      }
      occluded += e == Occlusion::kOccluded, ++checked;
    }
  }
  EXPECT_GT(occluded, checked / 10);
}

// The pixels of [x0, x1] x [y0, y1] (centres inside) of a w x h depth picture.
template <class Fn>
void for_rect_pixels(double x0, double y0, double x1, double y1, int w, int h, Fn&& fn) {
  for (int y = std::max(0, int(std::ceil(y0 - 0.5)));
       y <= std::min(h - 1, int(std::floor(y1 - 0.5))); ++y) {
    for (int x = std::max(0, int(std::ceil(x0 - 0.5)));
         x <= std::min(w - 1, int(std::floor(x1 - 0.5))); ++x)
      fn(x, y);
  }
}

TEST(Occlusion, RectanglesAreHiddenExactlyWhereEveryPixelIsNearer) {
  std::mt19937 rng(7);
  const View view = random_view(rng, 128, 96);
  const Occluders occ = random_occluders(rng, 300);
  OcclusionCuller exact(view, OcclusionMode::kExact, 1), fast(view, OcclusionMode::kFast, 1);
  exact.render_occluders(occ.positions, occ.indices);
  fast.render_occluders(occ.positions, occ.indices);
  const std::vector<float> depth = exact.depth();
  std::uniform_real_distribution<double> px(-10, 138), py(-10, 106), extent(0, 40), d(0.5, 6);
  int occluded = 0, visible = 0;
  for (int q = 0; q < 3000; ++q) {
    const double x0 = px(rng), y0 = py(rng), x1 = x0 + extent(rng), y1 = y0 + extent(rng);
    const double nearest = d(rng);
    bool any = false, behind = false, close = false;
    for_rect_pixels(x0, y0, x1, y1, 128, 96, [&](int x, int y) {
      const float z = depth[size_t(y) * 128 + size_t(x)];
      any = true;
      behind |= !(z < nearest);
      close |= std::abs(z - nearest) < 1e-4 * nearest;
    });
    const Occlusion e = exact.test_rect(x0, y0, x1, y1, nearest);
    const Occlusion f = fast.test_rect(x0, y0, x1, y1, nearest);
    if (!any) {
      EXPECT_EQ(e, Occlusion::kViewCulled);
      continue;
    }
    if (behind) {
      EXPECT_EQ(e, Occlusion::kVisible) << q;
    }
    if (!behind && !close) {
      EXPECT_EQ(e, Occlusion::kOccluded) << q;
    }
    if (e == Occlusion::kVisible) {
      EXPECT_NE(f, Occlusion::kOccluded) << q;
    }
    occluded += e == Occlusion::kOccluded, visible += e == Occlusion::kVisible;
  }
  EXPECT_GT(occluded, 300);
  EXPECT_GT(visible, 300);
  // The edges of the rules: before the near plane, beyond the far one, empty, the whole picture.
  EXPECT_EQ(exact.test_rect(0, 0, 128, 96, view.camera.near), Occlusion::kVisible);
  EXPECT_EQ(exact.test_rect(0, 0, 128, 96, view.camera.far * 2), Occlusion::kViewCulled);
  EXPECT_EQ(exact.test_rect(10.6, 10, 11.4, 20, 1.0), Occlusion::kViewCulled);  // no centre
  EXPECT_EQ(exact.test_rect(-1e9, -1e9, 1e9, 1e9, 19.0), exact.test_rect(0, 0, 128, 96, 19.0));
}

TEST(Occlusion, TheExactBufferIsTheZBuffersDepthAndTheFastOneNeverNearer) {
  std::mt19937 rng(3);
  for (int i = 0; i < 4; ++i) {
    const View view = random_view(rng, 150, 100);
    const Occluders occ = random_occluders(rng, 400);
    OcclusionCuller exact(view, OcclusionMode::kExact, 2), fast(view, OcclusionMode::kFast, 2);
    // In two calls: they add up.
    const size_t half = occ.indices.size() / 2 / 3 * 3;
    const std::span<const uint32_t> idx(occ.indices);
    for (OcclusionCuller* c : {&exact, &fast}) {
      c->render_occluders(occ.positions, idx.first(half));
      c->render_occluders(occ.positions, idx.subspan(half));
    }
    Scene s;
    test::add_mesh_object(s, occluder_mesh(occ));
    RenderOptions o;
    o.params["output"] = "depth";
    const Frame want = test::render_with("zbuffer", s, view, o);
    const std::vector<float> e = exact.depth(), f = fast.depth();
    size_t covered = 0, tight = 0;
    for (size_t p = 0; p < e.size(); ++p) {
      SCOPED_TRACE("view " + std::to_string(i) + " pixel " + std::to_string(p));
      if (std::isinf(want.depth[p])) {
        ASSERT_TRUE(std::isinf(e[p]));
      } else {
        ASSERT_NEAR(e[p], want.depth[p], 1e-5 * want.depth[p]);
        ++covered;
      }
      ASSERT_GE(f[p], e[p]);  // the fast buffer's depth is a far bound
      tight += std::isfinite(f[p]);
    }
    EXPECT_GT(covered, e.size() / 4);
    EXPECT_GT(tight, covered / 4);  // and it bounds a good part of the picture
  }
}

TEST(Occlusion, TheFastBufferIsTheSameOnEverySimdTarget) {
  std::mt19937 rng(17);
  const View view = random_view(rng, 203, 117);      // edges of part cells and part tiles
  Occluders occ = random_occluders(rng, 300, 0.2f);  // small triangles: the edge-function path
  const Occluders large = random_occluders(rng, 40, 1.5f);  // and the span walker's
  for (const uint32_t i : large.indices) occ.indices.push_back(uint32_t(occ.positions.size() + i));
  occ.positions.insert(occ.positions.end(), large.positions.begin(), large.positions.end());
  std::vector<float> first;
  for (const auto& [name, target] : test::simd_targets()) {
    SCOPED_TRACE(name);
    hwy::SetSupportedTargetsForTest(target);
    OcclusionCuller fast(view, OcclusionMode::kFast, 1);
    fast.render_occluders(occ.positions, occ.indices);
    const std::vector<float> d = fast.depth();
    if (first.empty()) {
      first = d;
      EXPECT_GT(std::count_if(d.begin(), d.end(), [](float z) { return std::isfinite(z); }),
                long(d.size() / 8));
    }
    EXPECT_EQ(d, first);
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(Occlusion, WindingPicksTheOccludersAndTheQueries) {
  const View view = test::pixel_view(64, 64);
  // A counter-clockwise (front-facing) square in front at z = 1, as two triangles; seen from +z
  // in world (x, -y).
  const std::vector<glm::vec3> square = {{0, 0, 1}, {64, 0, 1}, {64, -64, 1}, {0, -64, 1}};
  const std::vector<uint32_t> ccw = {0, 2, 1, 0, 3, 2}, cw = {0, 1, 2, 0, 2, 3};
  const Bounds behind{{10, -40, -5}, {30, -20, -3}};
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    OcclusionCuller c(view, mode, 1);
    c.render_occluders(square, cw, CullMode::kBack);  // clockwise: back-facing, dropped
    EXPECT_EQ(c.test_box(behind), Occlusion::kVisible);
    EXPECT_EQ(c.stats().occluder_triangles_culled, 2u);
    c.render_occluders(square, ccw, CullMode::kBack);
    EXPECT_EQ(c.test_box(behind), Occlusion::kOccluded);
    // A query seen from behind (clockwise) in front of the square counts only without culling.
    const std::vector<glm::vec3> near_square = {{5, -5, 3}, {20, -5, 3}, {20, -20, 3}};
    const std::vector<uint32_t> q = {0, 1, 2};
    EXPECT_EQ(c.test_triangles(near_square, q), Occlusion::kVisible);
    EXPECT_EQ(c.test_triangles(near_square, q, CullMode::kBack), Occlusion::kViewCulled);
    const OcclusionStats s = c.stats();
    EXPECT_EQ(s.occluder_triangles, 4u);
    EXPECT_EQ(s.queries, 4u);
    EXPECT_EQ(s.visible + s.occluded + s.view_culled, s.queries);
  }
}

TEST(Occlusion, AModelMatrixIsTheSameAsMovedPositions) {
  std::mt19937 rng(5);
  const View view = random_view(rng, 64, 48);
  Occluders occ = random_occluders(rng, 100);
  const glm::dmat4 model = glm::translate(glm::dmat4(1.0), glm::dvec3(0.3, -0.2, 0.1)) *
                           glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(0, 1, 0));
  OcclusionCuller a(view, OcclusionMode::kExact, 1), b(view, OcclusionMode::kExact, 1);
  a.render_occluders(occ.positions, occ.indices, CullMode::kNone, model);
  for (glm::vec3& p : occ.positions) p = glm::vec3(model * glm::dvec4(p, 1.0));
  b.render_occluders(occ.positions, occ.indices);
  EXPECT_EQ(a.depth(), b.depth());
}

TEST(Occlusion, AnswersAndBuffersDoNotDependOnTheThreadCount) {
  std::mt19937 rng(9);
  const View view = random_view(rng, 200, 130);
  const Occluders occ = random_occluders(rng, 2000);
  std::uniform_real_distribution<double> at(-1.4, 1.4), size(0.01, 0.3);
  std::vector<Bounds> boxes(2000);
  for (Bounds& b : boxes) {
    const glm::dvec3 c(at(rng), at(rng), at(rng)), h(size(rng), size(rng), size(rng));
    b = {c - h, c + h};
  }
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    OcclusionCuller one(view, mode, 1), two(view, mode, 2);
    one.render_occluders(occ.positions, occ.indices);
    two.render_occluders(occ.positions, occ.indices);
    EXPECT_EQ(one.depth(), two.depth());
    std::vector<Occlusion> a(boxes.size()), b(boxes.size());
    one.test_boxes(boxes, a);
    two.test_boxes(boxes, b);
    EXPECT_EQ(a, b);
    for (size_t i = 0; i < boxes.size(); i += 97) EXPECT_EQ(one.test_box(boxes[i]), a[i]);
    EXPECT_EQ(two.stats().queries, boxes.size());
  }
}

class OcclusionFiles : public test::ScratchDirTest {};

TEST_F(OcclusionFiles, TheDepthPictureShowsTheBuffer) {
  std::mt19937 rng(11);
  const View view = random_view(rng, 120, 80);
  const Occluders occ = random_occluders(rng, 200);
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    OcclusionCuller c(view, mode);
    c.render_occluders(occ.positions, occ.indices);
    const std::string path = (dir_ / "depth.png").string();
    c.write_depth_png(path);
    const test::Png png = test::read_png(path);
    EXPECT_EQ(png.width, 120);
    EXPECT_GT(png.height, 80 + explain_header_height(120));  // and a legend below
  }
}

// A box reaching to infinity, or beyond what a float holds, cannot be projected: it is visible
// (never culled), behind a wall or not.
TEST(Occlusion, BoxesBeyondFloatRangeAreVisible) {
  const View view = test::pixel_view(64, 64);
  const std::vector<glm::vec3> wall = {{0, 0, 1}, {64, 0, 1}, {64, -64, 1}, {0, -64, 1}};
  const std::vector<uint32_t> quad = {0, 2, 1, 0, 3, 2};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const OcclusionMode mode : {OcclusionMode::kExact, OcclusionMode::kFast}) {
    OcclusionCuller c(view, mode, 1);
    c.render_occluders(wall, quad);
    ASSERT_EQ(c.test_box({{10, -40, -5}, {30, -20, -3}}), Occlusion::kOccluded);
    EXPECT_EQ(c.test_box({{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}}), Occlusion::kVisible);
    EXPECT_EQ(c.test_box({{10, -40, -kInf}, {30, -20, -3}}), Occlusion::kVisible);
    EXPECT_EQ(c.test_box({{10, -40, -1e39}, {30, -20, -3}}), Occlusion::kVisible);
  }
}

// Pictures of one pixel, one row, one column: cells and tiles past the picture's edges.
TEST(Occlusion, TinyAndThinPicturesKeepTheFastBufferFarther) {
  std::mt19937 rng(23);
  const Occluders occ = random_occluders(rng, 300, 1.5f);
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{1, 300}, std::pair{300, 1}, std::pair{9, 5}}) {
    View view = random_view(rng, w, h);
    view.camera.projection = Projection::kPerspective;
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    OcclusionCuller exact(view, OcclusionMode::kExact, 2), fast(view, OcclusionMode::kFast, 2);
    exact.render_occluders(occ.positions, occ.indices);
    fast.render_occluders(occ.positions, occ.indices);
    const std::vector<float> e = exact.depth(), f = fast.depth();
    ASSERT_EQ(e.size(), size_t(w) * size_t(h));
    for (size_t p = 0; p < e.size(); ++p) EXPECT_GE(f[p], e[p]) << p;
    const Bounds all{{-2, -2, -2}, {2, 2, 2}};
    EXPECT_NE(exact.test_box(all), Occlusion::kOccluded);  // it holds the occluders
    EXPECT_NE(fast.test_box(all), Occlusion::kOccluded);
  }
}

TEST(Occlusion, BadInputIsAnErrorNamingTheElement) {
  View view;
  view.width = 32, view.height = 32;
  OcclusionCuller c(view);
  const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  test::expect_contains(test::error_of([&] {
                          c.render_occluders(p, std::vector<uint32_t>{0, 1});
                        }),
                        "render_occluders: 2 indices, not a multiple of 3");
  test::expect_contains(test::error_of([&] {
                          c.render_occluders(p, std::vector<uint32_t>{0, 1, 2, 0, 1, 7});
                        }),
                        "index 5 (triangle 1) is 7, past the 3 positions");
  const std::vector<glm::vec3> nan = {{0, 0, 0}, {1, std::nanf(""), 0}, {0, 1, 0}};
  test::expect_contains(test::error_of([&] {
                          c.test_triangles(nan, std::vector<uint32_t>{0, 1, 2});
                        }),
                        "test_triangles: position 1 is not finite");
  glm::dmat4 bad(1.0);
  bad[3][0] = std::numeric_limits<double>::infinity();
  test::expect_contains(
      test::error_of([&] {
        c.render_occluders(p, std::vector<uint32_t>{0, 1, 2}, CullMode::kNone, bad);
      }),
      "the model matrix is not finite");
  test::expect_contains(test::error_of([&] { c.test_rect(0, std::nan(""), 1, 1, 1); }),
                        "test_rect: a coordinate is NaN");
  test::expect_contains(test::error_of([&] { c.test_rect(0, 0, 1, 1, std::nan("")); }),
                        "nearest depth is NaN");
  test::expect_contains(test::error_of([&] {
                          c.test_box({{0, 0, std::nan("")}, {1, 1, 1}});
                        }),
                        "test_box");
  std::vector<Occlusion> out(1);
  test::expect_contains(test::error_of([&] { c.test_boxes(std::vector<Bounds>(2), out); }),
                        "test_boxes: 2 boxes but 1 answers");
  View zero = view;
  zero.width = 0;
  test::expect_contains(test::error_of([&] { OcclusionCuller bad_view(zero); }), "width");
  // Nothing drawn after the errors; an empty box is view-culled.
  EXPECT_EQ(c.stats().occluder_triangles, 0u);
  EXPECT_EQ(c.test_box(Bounds{}), Occlusion::kViewCulled);
}

}  // namespace
}  // namespace vsd
