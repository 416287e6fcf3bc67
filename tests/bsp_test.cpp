// BSP trees (src/algorithms/bsp): the traversal order along every ray, rooms whose order is
// known, splits that tile their polygons, and the algorithm's options against the ray caster.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "algorithms/bsp/bsp_tree.hpp"
#include "core/polygon.hpp"
#include "test_util.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

// Where the ray o + t d meets the convex planar polygon strictly inside (away from its edges by
// more than `margin` relative), or -1.
double hit(std::span<const glm::dvec3> poly, const glm::dvec3& o, const glm::dvec3& d,
           double margin = 1e-6) {
  const glm::dvec3 n = newell_normal(poly);
  const double den = glm::dot(n, d);
  if (std::abs(den) < 1e-12 * glm::length(n)) return -1;
  const double t = glm::dot(n, poly[0] - o) / den;
  if (t <= 0) return -1;
  const glm::dvec3 p = o + t * d;
  for (size_t i = 0; i < poly.size(); ++i) {
    const glm::dvec3 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    const double s = glm::dot(glm::cross(b - a, p - a), n) / (glm::length(b - a) * glm::length(n));
    if (s <= margin) return -1;
  }
  return t;
}

// For rays from the eye in many directions: every pair of fragments a ray meets comes in the
// order far before near. Returns the number of ordered pairs checked.
size_t check_order_along_rays(const BspTree& tree, const glm::dvec3& eye, uint32_t seed) {
  std::vector<uint32_t> order;
  uint64_t culled = 0;
  Camera cam;
  cam.eye = eye;
  cam.target = glm::dvec3(0.0);
  tree.order(cam, true, CullMode::kNone, order, culled);
  const Fragments& f = tree.fragments();
  EXPECT_EQ(order.size(), f.size()) << "every fragment drawn once";
  std::vector<size_t> position(f.size());
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = i;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  size_t pairs = 0;
  for (int r = 0; r < 3000; ++r) {
    const glm::dvec3 dir =
        glm::normalize(glm::dvec3(0.0) - eye + glm::dvec3(g(rng), g(rng), g(rng)));
    std::vector<std::pair<double, uint32_t>> hits;
    for (uint32_t i = 0; i < f.size(); ++i) {
      const double t = hit(f.corners(i), eye, dir);
      if (t > 0) hits.emplace_back(t, i);
    }
    std::sort(hits.begin(), hits.end());
    for (size_t k = 1; k < hits.size(); ++k) {
      // hits[k - 1] is nearer: it must be drawn after hits[k].
      if (hits[k].first - hits[k - 1].first < 1e-9) continue;
      ++pairs;
      EXPECT_GT(position[hits[k - 1].second], position[hits[k].second])
          << "ray " << r << ": fragment " << hits[k - 1].second << " (t " << hits[k - 1].first
          << ") drawn before " << hits[k].second << " (t " << hits[k].first << ")";
    }
  }
  return pairs;
}

// Random triangles in a cube, many crossing each other: the tree must split them so that a
// back-to-front order exists for every eye.
Fragments triangle_soup(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Fragments f;
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 c(u(rng), u(rng), u(rng));
    std::vector<glm::dvec3> t;
    for (int k = 0; k < 3; ++k) t.push_back(c + 0.9 * glm::dvec3(u(rng), u(rng), u(rng)));
    if (glm::length(newell_normal(t)) < 1e-3) continue;
    f.add(i, supporting_plane(t), t);
  }
  return f;
}

TEST(BspTree, EveryRayMeetsFragmentsFarBeforeNear) {
  for (const Splitter splitter : {Splitter::kFirst, Splitter::kRandom, Splitter::kHeuristic}) {
    BspTree tree;
    tree.build(triangle_soup(60, 7), splitter);
    EXPECT_GT(tree.stats().splits, 0u) << "crossing triangles must be split";
    size_t pairs = 0;
    const glm::dvec3 eyes[] = {{5, 1, 2}, {-3, -4, 1}, {0.2, 0.1, 0.3}, {0, 0, -6}};
    for (int e = 0; e < 4; ++e) pairs += check_order_along_rays(tree, eyes[e], uint32_t(e));
    EXPECT_GT(pairs, 1000u) << "the rays must cross the soup";
  }
}

TEST(BspTree, SplitPiecesTileTheirPolygons) {
  const Fragments in = triangle_soup(60, 11);
  BspTree tree;
  tree.build(in, Splitter::kFirst);
  std::map<int32_t, double> area_in, area_out;
  for (size_t i = 0; i < in.size(); ++i)
    area_in[in.face[i]] += glm::length(newell_normal(in.corners(i)));
  const Fragments& out = tree.fragments();
  size_t pieces = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    area_out[out.face[i]] += glm::length(newell_normal(out.corners(i)));
    pieces += tree.split()[i];
    // A piece keeps its polygon's plane: its corners lie on it.
    for (const glm::dvec3& p : out.corners(i)) EXPECT_NEAR(out.plane[i].distance(p), 0.0, 1e-9);
  }
  EXPECT_GT(pieces, 0u);
  for (const auto& [face, a] : area_in) EXPECT_NEAR(area_out[face], a, 1e-9 * a) << face;
  EXPECT_EQ(out.size(), in.size() + tree.stats().splits);
}

// Parallel walls z = 0, 1, 2 facing +z (faces 0, 1, 2) and one wall x = 3 facing -x (face 3):
// from each eye, the order of the walls along the view is known.
TEST(BspTree, RoomWallsInTheOrderEachEyeNeeds) {
  Fragments f;
  for (int k = 0; k < 3; ++k) {
    const double z = k;
    const std::vector<glm::dvec3> q = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
    f.add(k, supporting_plane(q), q);
  }
  const std::vector<glm::dvec3> side = {{3, -1, -1}, {3, -1, 3}, {3, 1, 3}, {3, 1, -1}};
  f.add(3, supporting_plane(side), side);
  BspTree tree;
  tree.build(f, Splitter::kFirst);
  const auto order_for = [&](glm::dvec3 eye, bool back_to_front) {
    Camera cam;
    cam.eye = eye;
    std::vector<uint32_t> order;
    uint64_t culled = 0;
    tree.order(cam, back_to_front, CullMode::kNone, order, culled);
    std::vector<int32_t> faces;
    for (uint32_t i : order) faces.push_back(tree.fragments().face[i]);
    return faces;
  };
  const auto before = [](const std::vector<int32_t>& o, int32_t a, int32_t b) {
    return std::find(o.begin(), o.end(), a) < std::find(o.begin(), o.end(), b);
  };
  std::vector<int32_t> o = order_for({0, 0, 10}, true);
  EXPECT_TRUE(before(o, 0, 1) && before(o, 1, 2)) << "from +z: 0, 1, 2";
  o = order_for({0, 0, -10}, true);
  EXPECT_TRUE(before(o, 2, 1) && before(o, 1, 0)) << "from -z: 2, 1, 0";
  o = order_for({0, 0, 1.5}, true);
  EXPECT_TRUE(before(o, 0, 1)) << "between walls 1 and 2: 0 behind 1";
  o = order_for({0, 0, 10}, false);
  EXPECT_TRUE(before(o, 2, 1) && before(o, 1, 0)) << "front to back from +z: 2, 1, 0";
  o = order_for({10, 0, 1}, true);  // beyond the side wall, which hides the rest
  EXPECT_EQ(o.back(), 3);
}

TEST(BspTree, NodeCullingDropsWhatFacesAway) {
  Scene s;
  s.meshes.push_back(test::box_mesh());
  s.objects.push_back(Object{});
  const View v = test::framed(s, 200, 150);
  RenderOptions o;
  o.cull = CullMode::kBack;
  const Frame f = test::render_with("bsp", s, v, o);
  EXPECT_EQ(f.stats.get("fragments_culled"), 3.0) << "three box sides face away";
  const Frame z = test::render_with("zbuffer", s, v, o);
  EXPECT_EQ(f.face, z.face);
  o.cull = CullMode::kFront;
  const Frame front = test::render_with("bsp", s, v, o);
  EXPECT_EQ(front.stats.get("fragments_culled"), 3.0);
  EXPECT_EQ(front.face, test::render_with("zbuffer", s, v, o).face);
}

TEST(Bsp, EverySplitterAndTraversalDrawsTheRayCastersPicture) {
  const Scene s = default_scene();  // interpenetrating boxes and a cycle of three bars
  const View v = test::framed(s, 480, 360);
  const Frame rays = test::render_with("raycast", s, v);
  auto bsp = make_algorithm("bsp");
  bsp->build(s);
  for (const char* splitter : {"heuristic", "first", "random"}) {
    SCOPED_TRACE(splitter);
    RenderOptions o;
    o.params["splitter"] = splitter;
    const Frame back = bsp->render(v, o);
    EXPECT_GE(test::face_agreement(back, rays), 0.999);
    EXPECT_GT(back.stats.get("splits"), 0.0);
    EXPECT_GE(back.stats.get("fragments_out"), back.stats.get("fragments_in"));
    o.params["traversal"] = "front-to-back";
    const Frame front = bsp->render(v, o);
    EXPECT_EQ(front.face, back.face);
    EXPECT_EQ(front.depth, back.depth);
    EXPECT_LT(front.stats.get("pixels_painted"), back.stats.get("pixels_painted"))
        << "front to back paints each pixel once";
    EXPECT_EQ(front.stats.get("pixels_painted"), front.stats.get("pixels_covered"));
  }
}

// Moving objects (the Quake split): the static environment in the tree, dynamic objects
// z-buffered into the painted frame. Moving a dynamic object rebuilds no tree; moving a static one
// does.
TEST(BspDynamic, MovingADynamicObjectRebuildsNoTree) {
  Scene s = default_scene();
  s.objects[1].dynamic = s.objects[4].dynamic = true;  // a box through the other, a stick
  const View v = test::framed(s, 320, 240);
  auto bsp = make_algorithm("bsp");
  bsp->build(s);
  const Frame before = bsp->render(v, {});
  EXPECT_EQ(before.stats.get("tree_builds"), 1.0);
  EXPECT_EQ(before.stats.get("dynamic_triangles"), 24.0);
  EXPECT_GT(before.stats.get("dynamic_pixels"), 1000.0);
  EXPECT_GE(test::face_agreement(before, test::render_with("raycast", s, v)), 0.999);
  for (int step = 1; step <= 3; ++step) {
    s.objects[1].transform[3] += glm::vec4(0.15f, 0.0f, -0.1f, 0.0f);
    bsp->update(s);
    const Frame moved = bsp->render(v, {});
    EXPECT_EQ(moved.stats.get("tree_builds"), 1.0) << "step " << step;
    EXPECT_GE(test::face_agreement(moved, test::render_with("raycast", s, v)), 0.999)
        << "step " << step;
  }
  s.objects[2].transform[3] += glm::vec4(0.0f, 0.2f, 0.0f, 0.0f);  // a static object
  bsp->update(s);
  EXPECT_EQ(bsp->render(v, {}).stats.get("tree_builds"), 2.0);
}

// A dynamic box pierced by a static wall and crossing the near plane: the z-buffer pass decides
// per pixel against the depth the painter left, so it needs no splitting.
TEST(BspDynamic, DynamicObjectThroughAWallAndTheNearPlane) {
  Scene s;
  test::add_mesh_object(s, test::box_mesh(glm::vec3(-3, -3, -0.05f), glm::vec3(3, 3, 0.05f)));
  test::add_mesh_object(s, test::box_mesh(glm::vec3(-1, -1, -2), glm::vec3(1, 1, 6)));
  s.objects[1].dynamic = true;
  View v;
  v.width = 200, v.height = 150;
  v.camera.eye = {0.3, 0.2, 5};
  v.camera.target = {0, 0, 0};
  v.camera.near = 0.5;
  const Frame f = test::render_with("bsp", s, v);
  const Frame rays = test::render_with("raycast", s, v);
  EXPECT_GE(test::face_agreement(f, rays), 0.999);
  EXPECT_GT(f.stats.get("dynamic_pixels"), 1000.0);
  EXPECT_EQ(
      f.stats.get("pixels_covered"),
      double(std::count_if(f.face.begin(), f.face.end(), [](int32_t id) { return id >= 0; })));
}

TEST(BspDynamic, VectorOutputNamesTheDynamicObject) {
  Scene s = default_scene();
  s.objects[2].dynamic = true;
  RenderOptions o;
  o.vector_output = true;
  const std::string e =
      test::error_of([&] { test::render_with("bsp", s, test::framed(s, 64, 48), o); });
  test::expect_contains(e, "objects[2] is dynamic");
  test::expect_contains(e, "--algo depthsort");
}

class BspExplain : public test::ScratchDirTest {};

TEST_F(BspExplain, PicturesOfTheTreeItsDepthsAndItsSplits) {
  const Scene s = default_scene();
  RenderOptions o;
  o.explain_dir = dir_.string();
  test::render_with("bsp", s, test::framed(s, 320, 240), o);
  for (const char* name : {"bsp_depth.png", "bsp_splits.png", "bsp_tree.svg"}) {
    EXPECT_GT(std::filesystem::file_size(dir_ / name), 1000u) << name;
  }
  std::stringstream in;
  in << std::ifstream(dir_ / "bsp_tree.svg").rdbuf();
  const std::string svg = in.str();  // one string: str() returns a new copy at every call
  EXPECT_NE(svg.find("BSP tree: "), std::string::npos);
  EXPECT_GT(std::count(svg.begin(), svg.end(), '\n'), 60) << "the top levels drawn";
}

}  // namespace
}  // namespace vsd
