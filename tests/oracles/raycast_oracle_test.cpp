// The ray caster against the oracles: Embree 3 (robust mode, one ray through each pixel centre) on
// the same rays — >= 99.95% of covered pixels the same face, depth within 1e-4 relative where the
// face is the same — and vsd's z-buffer, which snaps vertices to 1/256 pixel, so it may differ at a
// pixel whose centre lies within 1/512 pixel of an edge: >= 99.9% of covered pixels.
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "compare.hpp"
#include "core/triangle_scene.hpp"
#include "embree_reference.hpp"
#include "oracle_views.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

constexpr double kMinEmbree = 0.9995;
constexpr double kMinZBuffer = 0.999;
constexpr double kDepthTol = 1e-4;

Frame raycast(const Scene& s, const View& v, CullMode cull = CullMode::kNone) {
  auto rc = make_algorithm("raycast");
  rc->build(s);
  RenderOptions o;
  o.cull = cull;
  return rc->render(v, o);
}

void against_embree(const std::string& name, const Scene& s, const View& v) {
  SCOPED_TRACE(name);
  const Frame ours = raycast(s, v);
  const Frame ref = embree_render(triangulate(s), v);
  const Agreement a = compare(ours, ref, kDepthTol);
  std::printf("[ oracle ] %-32s embree   %9.5f%% of %zu covered pixels, %zu depth misses\n",
              name.c_str(), 100 * a.fraction, a.covered, a.depth_bad);
  EXPECT_GE(a.fraction, kMinEmbree);
  EXPECT_EQ(a.depth_bad, 0u);
  EXPECT_GT(a.covered, size_t(v.width) * v.height / 50) << "the view must show something";
}

void against_zbuffer(const std::string& name, const Scene& s, const View& v,
                     CullMode cull = CullMode::kNone) {
  SCOPED_TRACE(name);
  const Frame ours = raycast(s, v, cull);
  auto zb = make_algorithm("zbuffer");
  zb->build(s);
  RenderOptions o;
  o.cull = cull;
  const Frame ref = zb->render(v, o);
  const Agreement a = compare(ours, ref, kDepthTol);
  std::printf("[ oracle ] %-32s zbuffer  %9.5f%% of %zu covered pixels, %zu depth misses\n",
              name.c_str(), 100 * a.fraction, a.covered, a.depth_bad);
  EXPECT_GE(a.fraction, kMinZBuffer);
  EXPECT_EQ(a.depth_bad, 0u);
}

class RayCastOracleMeshes : public testing::TestWithParam<const char*> {};

TEST_P(RayCastOracleMeshes, AgreesWithEmbreeAndTheZBuffer) {
  const std::string name = GetParam();
  const Scene s = load_scene(mesh_path(name));
  against_embree(name, s, framed(s, 1024, 768));
  View ortho = framed(s, 1024, 768);
  ortho.camera.projection = Projection::kOrthographic;
  against_embree(name + " ortho", s, ortho);
  against_zbuffer(name, s, framed(s, 1600, 1200));
  against_zbuffer(name + " culled", s, framed(s, 1600, 1200), CullMode::kBack);
}

INSTANTIATE_TEST_SUITE_P(RayCastOracle, RayCastOracleMeshes, testing::ValuesIn(kOracleMeshes));

TEST(RayCastOracle, DefaultScene) {
  const Scene s = default_scene();
  against_embree("default scene", s, framed(s, 1024, 768));
  against_zbuffer("default scene", s, framed(s, 1600, 1200));
}

TEST(RayCastOracle, NearPlaneCuttingARealMesh) {
  const Scene s = load_scene(mesh_path("armadillo.off"));
  const View v = inside_view(s, 1024, 768);
  against_embree("armadillo near-plane", s, v);
  against_zbuffer("armadillo near-plane", s, v);
}

}  // namespace
}  // namespace vsd
