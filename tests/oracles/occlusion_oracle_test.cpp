// The occlusion-query API (vsd/occlusion.hpp) against Mesa's llvmpipe on the CGAL meshes: kExact's
// buffer is llvmpipe's depth buffer of the same occluders (>= 99.9% of covered pixels within 1e-3
// relative), and its box answers are llvmpipe's (a box drawn before the mesh shows a pixel or
// not) for >= 99% of random boxes, the rest within a pixel's width of the mesh's silhouette where
// the two rasterisers' snapping differs; kFast never calls occluded a box kExact sees.
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare.hpp"
#include "core/triangle_scene.hpp"
#include "mesa_reference.hpp"
#include "oracle_views.hpp"
#include "vsd/io.hpp"
#include "vsd/occlusion.hpp"

namespace vsd {
namespace {

// The triangles of `ts` as render_occluders takes them.
std::vector<uint32_t> indices_of(const TriangleScene& ts) {
  std::vector<uint32_t> out;
  out.reserve(ts.triangles.size() * 3);
  for (const glm::uvec3& t : ts.triangles) out.insert(out.end(), {t.x, t.y, t.z});
  return out;
}

class OcclusionOracle : public testing::TestWithParam<const char*> {};

TEST_P(OcclusionOracle, ExactBufferAndBoxesAreLlvmpipes) {
  const Scene mesh = load_scene(mesh_path(GetParam()));
  const View view = framed(mesh, 320, 240);
  const TriangleScene ts = triangulate(mesh);
  const std::vector<uint32_t> indices = indices_of(ts);
  OcclusionCuller exact(view, OcclusionMode::kExact), fast(view, OcclusionMode::kFast);
  exact.render_occluders(ts.flat.positions, indices);
  fast.render_occluders(ts.flat.positions, indices);

  MesaRenderer mesa(ts, view.width, view.height);
  mesa.set_depth_only(true);
  const Frame gl = mesa.render(view);
  Frame ours;
  ours.reshape(view.width, view.height);
  ours.depth = exact.depth();
  const Agreement d = compare_depth(ours, gl, 1e-3);
  std::printf("[ oracle ] %-24s occlusion buffer: %9.5f%% of %zu covered pixels within 1e-3\n",
              GetParam(), 100 * d.fraction, d.covered);
  EXPECT_GE(d.fraction, 0.999);
  EXPECT_GT(d.covered, size_t(view.width) * view.height / 20);

  // Random boxes around and inside the mesh, each drawn first (face ids 0 to 5) with the mesh.
  std::mt19937 rng(1);
  const Bounds b = mesh.bounds();
  std::uniform_real_distribution<double> u(0, 1);
  int agree = 0, boxes = 0, occluded = 0;
  for (int i = 0; i < 60; ++i) {
    const glm::dvec3 size = (b.max - b.min) * (0.02 + 0.15 * u(rng));
    const glm::dvec3 at = b.min + (b.max - b.min) * glm::dvec3(u(rng), u(rng), u(rng)) - size * 0.5;
    const Bounds box{at, at + size};
    Scene s;
    test::add_mesh_object(s, test::box_mesh(glm::vec3(box.min), glm::vec3(box.max)));
    s.meshes.push_back(mesh.meshes[0]);
    s.objects.push_back(mesh.objects[0]);
    s.objects.back().mesh = 1;
    const TriangleScene both = triangulate(s);
    MesaRenderer with_box(both, view.width, view.height);
    const Frame f = with_box.render(view);
    bool shown = false;
    for (const int32_t id : f.face) shown |= id >= 0 && id < 6;
    const Occlusion e = exact.test_box(box), q = fast.test_box(box);
    ++boxes;
    agree += (e == Occlusion::kVisible) == shown;
    occluded += e == Occlusion::kOccluded;
    if (e == Occlusion::kVisible) {
      EXPECT_NE(q, Occlusion::kOccluded) << "box " << i;
    }
  }
  std::printf("[ oracle ] %-24s occlusion boxes: %d of %d answers llvmpipe's, %d occluded\n",
              GetParam(), agree, boxes, occluded);
  EXPECT_GE(agree, boxes * 99 / 100);
  EXPECT_GT(occluded, boxes / 20);
}

INSTANTIATE_TEST_SUITE_P(Cgal, OcclusionOracle, testing::ValuesIn(kOracleMeshes));

}  // namespace
}  // namespace vsd
