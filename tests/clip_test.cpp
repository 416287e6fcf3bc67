// Homogeneous clipping, projection and view-axis depth.
#include <gtest/gtest.h>

#include <cmath>

#include "core/clip.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/camera.hpp"

namespace vsd {
namespace {

Camera looking_down_z() {
  Camera c;
  c.eye = {0, 0, 0};
  c.target = {0, 0, -1};
  c.up = {0, 1, 0};
  c.fovy = 90;
  c.near = 1;
  c.far = 10;
  return c;
}

TEST(Clip, TriangleCrossingNearPlaneKeepsItsVisiblePart) {
  const Camera c = looking_down_z();
  const glm::dmat4 m = projection_matrix(c, 1.0) * view_matrix(c);
  // One corner in front of the near plane, two behind the eye.
  ClipPolygon p;
  p.n = 3;
  p.v[0] = m * glm::dvec4(0, 0, -5, 1);
  p.v[1] = m * glm::dvec4(-1, 0, 2, 1);
  p.v[2] = m * glm::dvec4(1, 0, 2, 1);
  const auto planes = view_volume_planes();
  clip_polygon(p, planes[0]);
  ASSERT_EQ(p.n, 3);  // the tip in front of the near plane
  for (int i = 0; i < p.n; ++i) {
    EXPECT_GE(p.v[i].z + p.v[i].w, -1e-12);
    EXPECT_GT(p.v[i].w, 0.0);  // nothing left behind the eye
  }
  // The two new corners lie exactly on the near plane: w == near.
  int on_near = 0;
  for (int i = 0; i < p.n; ++i) on_near += std::abs(p.v[i].w - 1.0) < 1e-12;
  EXPECT_EQ(on_near, 2);
}

TEST(Clip, QuadWithOneCornerBehindBecomesAPentagon) {
  ClipPolygon p;
  p.n = 3;
  p.v[0] = {0, 0, 0, 1};
  p.v[1] = {1, 0, 0, 1};
  p.v[2] = {0, 0, -3, 1};  // behind the near plane z >= -w
  clip_polygon(p, view_volume_planes()[0]);
  EXPECT_EQ(p.n, 4);
}

TEST(Clip, WhollyBehindTheEyeIsEmpty) {
  const Camera c = looking_down_z();
  const glm::dmat4 m = projection_matrix(c, 1.0) * view_matrix(c);
  ClipPolygon p;
  p.n = 3;
  p.v[0] = m * glm::dvec4(0, 0, 3, 1);
  p.v[1] = m * glm::dvec4(1, 0, 4, 1);
  p.v[2] = m * glm::dvec4(0, 1, 5, 1);
  clip_polygon(p, view_volume_planes()[0]);
  EXPECT_EQ(p.n, 0);
}

TEST(Clip, SharedEdgeGetsIdenticalNewCorners) {
  const glm::dvec4 a{0.3, 0.1, -2, 1}, b{-0.2, 0.4, 0.5, 1}, c{0.9, -0.3, 0.2, 1},
      d{-0.7, -0.6, -0.1, 1};
  ClipPolygon p1, p2;
  p1.n = p2.n = 3;
  p1.v = {a, b, c};
  p2.v = {b, a, d};  // the shared edge runs the other way
  const glm::dvec4 plane = view_volume_planes()[0];
  clip_polygon(p1, plane);
  clip_polygon(p2, plane);
  bool found = false;
  for (int i = 0; i < p1.n; ++i) {
    for (int j = 0; j < p2.n; ++j)
      found |= p1.v[i] == p2.v[j] && std::abs(glm::dot(plane, p1.v[i])) < 1e-12;
  }
  EXPECT_TRUE(found);
}

TEST(Projection, PixelRayDepthIsViewAxisDepth) {
  View v;
  v.width = 64;
  v.height = 48;
  v.camera.eye = {1, 2, 3};
  v.camera.target = {-1, 0.5, -2};
  v.camera.fovy = 60;
  for (Projection proj : {Projection::kPerspective, Projection::kOrthographic}) {
    v.camera.projection = proj;
    v.camera.ortho = 2;
    const glm::dmat4 m =
        projection_matrix(v.camera, double(v.width) / v.height) * view_matrix(v.camera);
    for (double px : {0.5, 10.5, 63.5}) {
      for (double py : {0.5, 30.5, 47.5}) {
        const PixelRay r = pixel_ray(v, px, py);
        const glm::dvec3 p = r.origin + r.direction * 7.0;
        EXPECT_NEAR(view_depth(v.camera, p), 7.0, 1e-9);
        // The point projects back onto the same image point (y down).
        const glm::dvec4 c = m * glm::dvec4(p, 1.0);
        EXPECT_NEAR((c.x / c.w * 0.5 + 0.5) * v.width, px, 1e-9);
        EXPECT_NEAR((0.5 - c.y / c.w * 0.5) * v.height, py, 1e-9);
      }
    }
  }
}

// A ground plane reaching far behind the eye: the z-buffer shows exactly the part in front of the
// near plane, with the analytic depth of a horizontal plane seen from height 1.
TEST(Clip, GroundPlaneBehindTheEyeRendersItsVisiblePart) {
  Scene s;
  test::MeshBuilder b;
  Mesh& m = b.mesh;
  m.positions = {{-50, 0, -50}, {-50, 0, 50}, {50, 0, 50}, {50, 0, -50}};
  m.add_face({0, 1, 2, 3});
  test::add_mesh_object(s, m);
  View v;
  v.width = 80;
  v.height = 60;
  v.camera.eye = {0, 1, 0};
  v.camera.target = {0, 0.8, -1};
  v.camera.near = 0.05;
  v.camera.far = 40;
  auto zb = make_algorithm("zbuffer");
  zb->build(s);
  const Frame f = zb->render(v, {});
  int covered = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const PixelRay r = pixel_ray(v, x + 0.5, y + 0.5);
      const double t = r.direction.y < 0 ? -1.0 / r.direction.y : INFINITY;  // plane y = 0
      const glm::dvec3 hit = r.origin + r.direction * t;
      const bool expect =
          t >= v.camera.near && t <= v.camera.far && std::abs(hit.x) < 50 && std::abs(hit.z) < 50;
      const size_t p = f.pixel(x, y);
      // Pixels within a hair of the far plane may go either way.
      if (std::abs(t - v.camera.far) < 1e-3 * v.camera.far) continue;
      ASSERT_EQ(f.face[p], expect ? 0 : -1) << x << "," << y;
      if (expect) {
        EXPECT_NEAR(f.depth[p], t, 1e-4 * t);
        ++covered;
      }
    }
  }
  EXPECT_GT(covered, v.width * v.height / 4);
}

}  // namespace
}  // namespace vsd
