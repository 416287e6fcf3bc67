// vsd::SceneQuery: first hit (face, t, point, normal, barycentrics), occlusion, line of sight,
// visible faces and the batch versions.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"

namespace vsd {
namespace {

// The cube [-1, 1]^3, outward-facing quads; face 1 is +x, face 5 is +z.
Scene cube() {
  Scene s;
  test::add_mesh_object(s, test::box_mesh());
  return s;
}

TEST(RayCastQuery, FirstHitReportsFacePointNormalAndBarycentrics) {
  const Scene s = cube();
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{0.25, -0.5, 5}, {0, 0, -2}});
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.face, 5);
  EXPECT_NEAR(h.t, 2.0, 1e-6);  // in units of the direction's length
  EXPECT_NEAR(glm::length(h.point - glm::dvec3(0.25, -0.5, 1)), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(h.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-6);
  EXPECT_EQ(h.barycentric, glm::dvec2(0.0));  // a quad has none (triangles: the next test)
  // From inside, the far wall; beyond tmax, nothing.
  const RayHit inside = q.first_hit({{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(inside.face, 1);
  EXPECT_NEAR(inside.t, 1.0, 1e-6);
  EXPECT_FALSE(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}}, 3.9).hit());
  EXPECT_TRUE(q.first_hit({{0.25, -0.5, 5}, {0, 0, -1}}, 4.0).hit());  // tmax is inclusive
  EXPECT_FALSE(q.first_hit({{0, 0, 5}, {0, 0, 0}}).hit());             // zero direction
}

TEST(RayCastQuery, BarycentricsReconstructThePoint) {
  test::MeshBuilder b;
  b.face({b.vertex(0, 0), b.vertex(0, 10), b.vertex(10, 0)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{2, -3, 5}, {0, 0, -1}});
  ASSERT_TRUE(h.hit());
  const glm::dvec3 a(0, 0, 0), bb(0, -10, 0), c(10, 0, 0);
  const glm::dvec3 p =
      (1 - h.barycentric.x - h.barycentric.y) * a + h.barycentric.x * bb + h.barycentric.y * c;
  EXPECT_NEAR(glm::length(p - h.point), 0.0, 1e-5);
}

TEST(RayCastQuery, SphereNormalIsOutwardUnderAnyTransform) {
  Scene s;
  Object e;
  e.kind = Object::Kind::kSphere;
  e.transform = glm::scale(glm::translate(glm::mat4(1.0f), {0, 0, -5}), glm::vec3(1, 2, 1));
  s.objects.push_back(e);
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{0, 0, 0}, {0, 0, -1}});
  ASSERT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, 4.0, 1e-5);
  EXPECT_NEAR(glm::length(h.normal - glm::dvec3(0, 0, 1)), 0.0, 1e-6);
  // Off axis on the ellipsoid x^2 + (y/2)^2 + z^2 = 1 around (0, 0, -5): the normal is the
  // gradient (x, y/4, z), normalised.
  const RayHit g = q.first_hit({{-5, 1, -5}, {1, 0, 0}});
  ASSERT_TRUE(g.hit());
  const glm::dvec3 l = g.point - glm::dvec3(0, 0, -5);
  EXPECT_NEAR(glm::length(g.normal - glm::normalize(glm::dvec3(l.x, l.y / 4, l.z))), 0.0, 1e-5);
}

TEST(RayCastQuery, OcclusionAndLineOfSight) {
  const SceneQuery q(cube());
  EXPECT_TRUE(q.occluded({{0, 0, 5}, {0, 0, -1}}));
  EXPECT_FALSE(q.occluded({{0, 0, 5}, {0, 0, -1}}, 3.5));
  EXPECT_FALSE(q.occluded({{3, 0, 5}, {0, 0, -1}}));
  EXPECT_FALSE(q.line_of_sight({0, 0, 5}, {0, 0, -5}));  // through the cube
  EXPECT_TRUE(q.line_of_sight({3, 0, 5}, {3, 0, -5}));   // beside it
  EXPECT_TRUE(q.line_of_sight({0, 0, 1}, {0, 0, 5}));    // from a point on its surface
  EXPECT_TRUE(q.line_of_sight({0, 0, 0}, {0, 0, 1}));    // from inside to that point
}

TEST(RayCastQuery, VisibleFacesMatchTheRenderedFrame) {
  const std::string path = std::string(VSD_MESH_DIR) + "/elephant.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  const Scene s = load_scene(path);
  View v = test::framed(s, 200, 150);
  auto rc = make_algorithm("raycast");
  rc->build(s);
  const Frame f = rc->render(v, {});
  std::vector<uint64_t> count(s.face_count(), 0);
  for (int32_t id : f.face) {
    if (id >= 0) ++count[size_t(id)];
  }
  const SceneQuery q(s);
  const std::vector<FaceCount> seen = q.visible_faces(v, 1);
  size_t nonzero = 0;
  for (uint64_t c : count) nonzero += c > 0;
  ASSERT_EQ(seen.size(), nonzero);
  for (const FaceCount& fc : seen) EXPECT_EQ(fc.pixels, count[size_t(fc.face)]) << fc.face;
  const std::vector<FaceCount> again = q.visible_faces(v, 3);
  ASSERT_EQ(again.size(), seen.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(again[i].pixels, seen[i].pixels);
}

TEST(RayCastQuery, BatchesEqualSingleQueriesForAnyThreadCount) {
  const SceneQuery q(cube());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Ray> rays(1000);
  for (Ray& r : rays) r = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
  for (int threads : {1, 2, 5}) {
    const std::vector<RayHit> hits = q.first_hit(rays, 2.0, threads);
    const std::vector<uint8_t> occ = q.occluded(rays, 2.0, threads);
    ASSERT_EQ(hits.size(), rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
      const RayHit one = q.first_hit(rays[i], 2.0);
      EXPECT_EQ(hits[i].face, one.face);
      EXPECT_EQ(hits[i].t, one.t);
      EXPECT_EQ(occ[i] != 0, one.hit());
    }
  }
}

}  // namespace
}  // namespace vsd
