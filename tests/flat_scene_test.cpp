// The flattened scene every algorithm starts from: polygons kept, face ids in load order, world
// positions transformed once; its triangulation and the per-face table.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/face_table.hpp"
#include "core/flat_scene.hpp"
#include "core/triangle_scene.hpp"
#include "test_util.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

// A quad, a sphere, then an L-shaped hexagon (not convex) moved by a transform.
Scene mixed_scene() {
  Scene s;
  Mesh quad;
  quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.add_face({0, 1, 2, 3});
  test::add_mesh_object(s, quad);
  Object sphere;
  sphere.kind = Object::Kind::kSphere;
  s.objects.push_back(sphere);
  Mesh ell;
  ell.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  ell.add_face({0, 1, 2, 3, 4, 5});
  ell.add_face({0, 2, 1});
  test::add_mesh_object(s, ell, glm::translate(glm::mat4(1.0f), glm::vec3(10, 0, 0)));
  return s;
}

TEST(FlatScene, KeepsPolygonsAndFaceIdsInLoadOrder) {
  const FlatScene f = flatten(mixed_scene());
  ASSERT_EQ(f.polygons(), 3u);
  EXPECT_EQ(f.face[0], 0);
  EXPECT_EQ(f.face[1], 2);  // the sphere took id 1
  EXPECT_EQ(f.face[2], 3);
  EXPECT_EQ(f.polygon(0).size(), 4u);
  EXPECT_EQ(f.polygon(1).size(), 6u);
  EXPECT_EQ(f.polygon(2).size(), 3u);
  ASSERT_EQ(f.positions.size(), 10u);
  EXPECT_EQ(f.positions[f.polygon(1)[1]], glm::vec3(12, 0, 0));  // moved by its transform
  EXPECT_EQ(f.polygon(2)[1], f.polygon(1)[2]);                   // the mesh shares its vertices
}

TEST(FlatScene, TriangulationKeepsFaceIdsAndArea) {
  const TriangleScene ts = triangulate(mixed_scene());
  ASSERT_EQ(ts.triangles.size(), 2u + 4u + 1u);  // n - 2 per polygon
  const int32_t faces[] = {0, 0, 2, 2, 2, 2, 3};
  double ell_area = 0;
  for (size_t t = 0; t < ts.triangles.size(); ++t) {
    EXPECT_EQ(ts.tri_face[t], faces[t]);
    const glm::dvec3 a(ts.flat.positions[ts.triangles[t].x]),
        b(ts.flat.positions[ts.triangles[t].y]), c(ts.flat.positions[ts.triangles[t].z]);
    const double area = glm::cross(b - a, c - a).z * 0.5;
    if (faces[t] == 2) {
      EXPECT_GT(area, 0) << "each triangle wound like its polygon";
      ell_area += area;
    }
  }
  EXPECT_DOUBLE_EQ(ell_area, 3.0);  // the L covers three unit squares, triangulated
}

TEST(FlatScene, FaceTableCoversEveryObjectKind) {
  Scene s = mixed_scene();
  Object plane;
  plane.kind = Object::Kind::kPlane;
  plane.plane = {{0, 0, 0}, {0, 1, 1}};
  plane.transform =
      glm::scale(glm::mat4(1.0f), glm::vec3(1, 2, 1));  // normals by inverse transpose
  s.objects.push_back(plane);
  Mesh sliver;
  sliver.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  sliver.add_face({0, 1, 2});
  test::add_mesh_object(s, sliver);
  const FaceTable t = face_table(s, flatten(s));
  ASSERT_EQ(t.normal.size(), s.face_count());
  EXPECT_EQ(t.normal[0], glm::vec3(0, 0, 1));
  EXPECT_EQ(t.normal[1], glm::vec3(0.0f));  // a sphere has no plane
  const glm::vec3 n = t.normal[4];
  EXPECT_NEAR(n.y * 2, n.z, 1e-6) << "(0, 1, 1) through the inverse transpose of scale(1, 2, 1)";
  EXPECT_EQ(t.degenerate, 1u);
  EXPECT_EQ(t.normal[5], glm::vec3(0.0f));
}

TEST(FlatScene, SameOnEveryThreadCount) {
  const std::string path = std::string(VSD_MESH_DIR) + "/armadillo.off";
  const Scene s = load_scene(path);
  const auto with_threads = [&](int n) {
    TriangleScene ts;
    tbb::task_arena(n).execute([&] { ts = triangulate(s); });
    return ts;
  };
  const TriangleScene one = with_threads(1), two = with_threads(2);
  EXPECT_TRUE(one.flat.positions == two.flat.positions);
  EXPECT_TRUE(one.flat.corners == two.flat.corners);
  EXPECT_TRUE(one.triangles == two.triangles);
  EXPECT_TRUE(one.tri_face == two.tri_face);
}

}  // namespace
}  // namespace vsd
