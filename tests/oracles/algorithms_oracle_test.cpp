// Every registered algorithm but the ray caster (tests/oracles/raycast_oracle_test.cpp) against
// the oracles: Embree 3 (one ray through each pixel centre) and Mesa's llvmpipe (OpenGL with the
// depth test on, faces drawn with their id as colour), on real CGAL meshes and on adversarial
// scenes: >= 99.9% of covered pixels the same face, view-axis depth within 1e-3 relative where
// the face is the same. The oracles render each case once for all the algorithms.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "compare.hpp"
#include "core/triangle_scene.hpp"
#include "embree_reference.hpp"
#include "mesa_reference.hpp"
#include "oracle_views.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

constexpr double kMinAgreement = 0.999;
constexpr double kDepthTol = 1e-3;

struct Case {
  std::string name;
  Scene scene;
  View view;
  CullMode cull = CullMode::kNone;
  // Edges and corners exactly on pixel centres: the fill rule decides those pixels, and Embree
  // (which counts a ray on an edge as a hit for both triangles) has none; llvmpipe has GL's, ours.
  bool centres_on_edges = false;
};

// The algorithms to check: every one vsd has but the ray caster, in registry order, and the
// variants that decide visibility another way (the scan-line's sorted spans).
struct UnderTest {
  std::string label, name;
  std::map<std::string, std::string> params;
};
std::vector<UnderTest> algorithms_under_test() {
  std::vector<UnderTest> all;
  for (const AlgorithmInfo& a : algorithms()) {
    if (a.name != "raycast") all.push_back({a.name, a.name, {}});
  }
  all.push_back({"scan/spans", "scanline", {{"method", "sorted-spans"}}});
  return all;
}

void check(const Case& c) {
  SCOPED_TRACE(c.name);
  const TriangleScene ts = triangulate(c.scene);
  // Embree has no culling and no fill rule: compare with it only where neither matters.
  const bool with_embree = c.cull == CullMode::kNone && !c.centres_on_edges;
  Frame rays;
  if (with_embree) rays = embree_render(ts, c.view);
  MesaRenderer mesa(ts, c.view.width, c.view.height);
  const Frame gl = mesa.render(c.view, c.cull);
  const auto ranges = test::face_depth_ranges(c.scene, c.view.camera);
  for (const UnderTest& u : algorithms_under_test()) {
    const std::string& algo = u.label;
    SCOPED_TRACE(algo);
    auto a = make_algorithm(u.name);
    a->build(c.scene);
    RenderOptions o;
    o.cull = c.cull;
    o.params = u.params;
    const Frame ours = a->render(c.view, o);
    if (with_embree) {
      const Agreement e = compare(ours, rays, kDepthTol);
      std::printf(
          "[ oracle ] %-28s %-9s embree   %9.5f%% of %zu covered pixels, %zu depth "
          "misses\n",
          c.name.c_str(), algo.c_str(), 100 * e.fraction, e.covered, e.depth_bad);
      EXPECT_GE(e.fraction, kMinAgreement);
      EXPECT_EQ(e.depth_bad, 0u);
      EXPECT_GT(e.covered, size_t(c.view.width) * c.view.height / 50)
          << "the view must show something";
    }
    const Agreement m = compare(ours, gl, kDepthTol, &ranges);
    std::printf("[ oracle ] %-28s %-9s llvmpipe %9.5f%% of %zu covered pixels, %zu depth misses\n",
                c.name.c_str(), algo.c_str(), 100 * m.fraction, m.covered, m.depth_bad);
    EXPECT_GE(m.fraction, kMinAgreement);
    EXPECT_EQ(m.depth_bad, 0u);
  }
}

class RealMeshes : public testing::TestWithParam<const char*> {};

TEST_P(RealMeshes, PerspectiveOrthographicAndCulled) {
  const std::string path = mesh_path(GetParam());
  const Scene s = load_scene(path);
  Case c{std::string(GetParam()), s, framed(s, 1600, 1200)};
  check(c);
  c.name += " culled";
  c.cull = CullMode::kBack;
  check(c);
  c.name = std::string(GetParam()) + " ortho";
  c.cull = CullMode::kNone;
  c.view.camera.projection = Projection::kOrthographic;
  check(c);
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealMeshes, testing::ValuesIn(kOracleMeshes));

TEST(Adversarial, NearPlaneCuttingARealMesh) {
  const Scene s = load_scene(mesh_path("armadillo.off"));
  check({"armadillo near-plane", s, inside_view(s, 800, 600)});
}

TEST(Adversarial, DefaultSceneInterpenetrationAndCycle) {
  const Scene s = default_scene();
  check({"default scene", s, framed(s, 1024, 768)});
}

// Dynamic objects (Object::dynamic) drawn apart from the static environment (the BSP z-buffers
// them into its painted frame): the interpenetrating boxes, one stick of the cycle and the
// armadillo move; the ground, the sheet through the boxes and the other sticks stay.
TEST(Adversarial, DynamicObjectsInAStaticEnvironment) {
  Scene s = default_scene();
  for (const size_t o : {size_t(1), size_t(2), size_t(5), s.objects.size() - 1}) {
    s.objects[o].dynamic = true;
  }
  check({"default scene dynamic", s, framed(s, 1024, 768)});
  check({"default scene dynamic inside", s, inside_view(s, 800, 600)});
}

TEST(Adversarial, GroundPlaneReachingBehindTheEye) {
  Scene s = default_scene();  // its ground is a 12 x 12 square
  View v;
  v.width = 960;
  v.height = 540;
  v.camera.eye = {0.5, 0.35, 4.5};  // low over the ground, which extends far behind the eye
  v.camera.target = {-0.5, 0.6, 0.0};
  v.camera.fovy = 70;
  v.camera.near = 0.01;
  v.camera.far = 30;
  check({"ground behind eye", s, v});
}

// What a scan-line's tables find hardest, in a view where world x, y are pixel coordinates:
// slivers fanned from a corner on a pixel centre, triangles whose horizontal edges lie on rows of
// centres, corners on centres, tilted quads penetrating each other and a polygon pierced by a
// thin spike.
TEST(Adversarial, SliversHorizontalEdgesAndPixelCentres) {
  test::MeshBuilder b;
  const uint32_t apex = b.vertex(200.5, 150.5, -2);
  for (int k = 0; k < 90; ++k) {  // slivers: 4 degrees apart, a quarter-pixel wide at the rim
    const double a = k * glm::radians(4.0);
    const double r = 140;
    const uint32_t p = b.vertex(200.5 + r * std::cos(a), 150.5 + r * std::sin(a), -2 - (k % 7));
    const uint32_t q =
        b.vertex(200.5 + r * std::cos(a) + 0.25 * std::sin(a), 150.5 + r * std::sin(a), -3);
    b.face({apex, p, q});
  }
  for (int k = 0; k < 12; ++k) {  // horizontal edges on rows of centres, corners on centres
    const double x = 20.5 + 30 * k, y = 10.5 + 20 * (k % 5);
    b.face(
        {b.vertex(x, y, -1.0 - k), b.vertex(x + 40, y, -1.0 - k), b.vertex(x + 20, y + 37, 2.0)});
    b.face({b.vertex(x, y + 60, 1.5), b.vertex(x + 20, y + 30, -6), b.vertex(x + 40, y + 60, 1.5)});
  }
  // Two tilted quads through each other, and a spike through a quad.
  b.face({b.vertex(60.5, 180.5, -8), b.vertex(340.5, 180.5, 2), b.vertex(340.5, 290.5, 2),
          b.vertex(60.5, 290.5, -8)});
  b.face({b.vertex(60.5, 200.5, 2), b.vertex(340.5, 200.5, -8), b.vertex(340.5, 280.5, -8),
          b.vertex(60.5, 280.5, 2)});
  b.face({b.vertex(250, 20, -4), b.vertex(390, 20, -4), b.vertex(390, 120, -4),
          b.vertex(250, 120, -4)});
  b.face({b.vertex(260.5, 70.5, -12), b.vertex(380.5, 60.5, 3), b.vertex(380.5, 80.5, 3)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  check({"slivers and pixel centres", s, test::pixel_view(400, 300), CullMode::kNone, true});
}

// A wall surrounding the whole view, a thousand triangles smaller than a pixel scattered in
// front of it, two quads piercing each other and a floor running behind the eye through the near
// plane: what an area subdivision finds easiest (the wall) and hardest (the specks), seen in
// perspective.
TEST(Adversarial, SurroundingWallSubPixelSpecksAndNearPlane) {
  Mesh m;
  const auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const auto i = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c, d});
    m.add_face({i, i + 1, i + 2, i + 3});
  };
  quad({-100, -100, -20}, {100, -100, -20}, {100, 100, -20}, {-100, 100, -20});  // the wall
  quad({-3, -1, -8}, {3, -1, -4}, {3, 2, -4}, {-3, 2, -8});                      // two piercing
  quad({-3, -1, -4}, {3, -1, -8}, {3, 2, -8}, {-3, 2, -4});
  quad({-6, -2, 4}, {6, -2, 4}, {6, -2, -19}, {-6, -2, -19});  // the floor, behind the eye too
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-4, 4), du(-0.0015, 0.0015);
  for (int k = 0; k < 1000; ++k) {
    const glm::dvec3 p(u(rng), u(rng) * 0.6, -3 - 0.3 * std::abs(u(rng)));
    const auto i = uint32_t(m.positions.size());
    for (int c = 0; c < 3; ++c) m.positions.emplace_back(p + glm::dvec3(du(rng), du(rng), 0));
    m.add_face({i, i + 1, i + 2});
  }
  Scene s;
  test::add_mesh_object(s, m);
  View v;
  v.width = 800, v.height = 600;
  v.camera.eye = {0, 0, 0};
  v.camera.target = {0, 0, -1};
  v.camera.near = 0.05, v.camera.far = 50;
  check({"wall, specks, near plane", s, v});
}

// Three long quads in a cycle and two quads crossing along a line, close up.
TEST(Adversarial, CyclicOverlapAndCrossingQuads) {
  check({"cycle and crossing", test::cycle_and_crossing_quads(),
         test::cycle_and_crossing_view(800, 800)});
}

}  // namespace
}  // namespace vsd
