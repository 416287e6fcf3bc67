// Every registered algorithm but the ray caster (tests/oracles/raycast_oracle_test.cpp) against
// the oracles: Embree 3 (one ray through each pixel centre) and Mesa's llvmpipe (OpenGL with the
// depth test on, faces drawn with their id as colour), on real CGAL meshes and on adversarial
// scenes: >= 99.9% of covered pixels the same face, view-axis depth within 1e-3 relative where
// the face is the same. The oracles render each case once for all the algorithms.
#include <cmath>
#include <cstdio>
#include <filesystem>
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
};

// The algorithms to check: every one vsd has but the ray caster, in registry order.
std::vector<std::string> algorithms_under_test() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : algorithms()) {
    if (a.name != "raycast") names.push_back(a.name);
  }
  return names;
}

void check(const Case& c) {
  SCOPED_TRACE(c.name);
  const TriangleScene ts = triangulate(c.scene);
  // Embree has no culling: compare with it only where culling is off.
  Frame rays;
  if (c.cull == CullMode::kNone) rays = embree_render(ts, c.view);
  MesaRenderer mesa(ts, c.view.width, c.view.height);
  const Frame gl = mesa.render(c.view, c.cull);
  const auto ranges = test::face_depth_ranges(c.scene, c.view.camera);
  for (const std::string& algo : algorithms_under_test()) {
    SCOPED_TRACE(algo);
    auto a = make_algorithm(algo);
    a->build(c.scene);
    RenderOptions o;
    o.cull = c.cull;
    const Frame ours = a->render(c.view, o);
    if (c.cull == CullMode::kNone) {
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

INSTANTIATE_TEST_SUITE_P(Cgal, RealMeshes,
                         testing::Values("armadillo.off", "ChineseDragon-10kv.off", "bunny00.off",
                                         "fandisk.off", "elephant.off", "cow.off"));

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

// Three long quads in a cycle and two quads crossing along a line, close up.
TEST(Adversarial, CyclicOverlapAndCrossingQuads) {
  check({"cycle and crossing", test::cycle_and_crossing_quads(),
         test::cycle_and_crossing_view(800, 800)});
}

}  // namespace
}  // namespace vsd
