// The two references must agree with each other before they can judge vsd: Embree (rays through
// pixel centres) and Mesa's llvmpipe (OpenGL rasterisation) on hand-made scenes and a real mesh.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "compare.hpp"
#include "embree_reference.hpp"
#include "mesa_reference.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

constexpr double kMinAgreement = 0.999;
constexpr double kDepthTol = 1e-3;

uint32_t add_vertex(Mesh& mesh, float x, float y, float z) {
  mesh.positions.emplace_back(x, y, z);
  return static_cast<uint32_t>(mesh.positions.size() - 1);
}

void add_triangle(Mesh& mesh, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  mesh.add_face({add_vertex(mesh, a.x, a.y, a.z), add_vertex(mesh, b.x, b.y, b.z),
                 add_vertex(mesh, c.x, c.y, c.z)});
}

Scene one_mesh_scene(Mesh mesh) {
  Scene scene;
  scene.meshes.push_back(std::move(mesh));
  scene.objects.push_back(Object{});
  return scene;
}

// Face 0: a triangle in the plane z = 0; face 1: a larger one behind it (z = -1) that shows around
// it; face 2: a tilted quad on the left; face 3: a clockwise (back-facing) triangle on the right.
Scene hand_scene() {
  Mesh mesh;
  add_triangle(mesh, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
  add_triangle(mesh, {-0.5f, -0.8f, -1}, {1.5f, -0.8f, -1}, {0.5f, 1.2f, -1});
  const uint32_t q0 = add_vertex(mesh, -2.2f, -1, 0.5f), q1 = add_vertex(mesh, -1.2f, -1, -0.5f),
                 q2 = add_vertex(mesh, -1.2f, 1, -0.5f), q3 = add_vertex(mesh, -2.2f, 1, 0.5f);
  mesh.add_face({q0, q1, q2, q3});
  add_triangle(mesh, {1.3f, -1, 0.2f}, {1.8f, 1, 0.2f}, {2.2f, -1, 0.2f});
  return one_mesh_scene(std::move(mesh));
}

// Looking down -z from z = 5, so the plane z = 0 is at depth 5. The odd offsets keep pixel centres
// off the scene's edges: an exact tie may resolve either way (DESIGN.md §1), and Embree's rays
// count an edge as inside while OpenGL's top-left rule does not always.
View front_view(Projection projection) {
  View view;
  view.width = 160;
  view.height = 120;
  view.camera.eye = {0.0123, 0.0371, 5};
  view.camera.target = {0.0123, 0.0371, 0};
  view.camera.near = 1;
  view.camera.far = 20;
  view.camera.projection = projection;
  view.camera.ortho = 1.63;
  return view;
}

std::map<int32_t, size_t> face_pixels(const Frame& frame) {
  std::map<int32_t, size_t> count;
  for (int32_t f : frame.face) ++count[f];
  return count;
}

void expect_agreement(const TriangleScene& ts, const View& view, const std::string& what) {
  const Frame embree = embree_render(ts, view);
  MesaRenderer mesa(ts, view.width, view.height);
  const Frame gl = mesa.render(view);
  ASSERT_EQ(embree.face.size(), gl.face.size());
  const Agreement a = compare(embree, gl, kDepthTol);
  EXPECT_GT(a.covered, 0u) << what;
  EXPECT_GE(a.fraction, kMinAgreement)
      << what << ": " << a.same_face << " of " << a.covered << " covered pixels agree";
  EXPECT_LE(static_cast<double>(a.depth_bad),
            (1.0 - kMinAgreement) * static_cast<double>(a.covered))
      << what << ": " << a.depth_bad << " same-face pixels differ in depth";
}

TEST(References, MesaIsLlvmpipe) {
  const TriangleScene ts = triangulate(hand_scene());
  MesaRenderer mesa(ts, 8, 8);
  EXPECT_NE(mesa.gl_renderer().find("llvmpipe"), std::string::npos);
}

TEST(References, HandSceneExactValues) {
  const TriangleScene ts = triangulate(hand_scene());
  for (Projection p : {Projection::kPerspective, Projection::kOrthographic}) {
    const View view = front_view(p);
    MesaRenderer mesa(ts, view.width, view.height);
    for (const Frame& frame : {embree_render(ts, view), mesa.render(view)}) {
      // Just above the image centre only face 0 (z = 0, depth 5) can be seen; just below the
      // left, right and top corners of face 0, face 1 (z = -1, depth 6) shows.
      const size_t centre = frame.pixel(80, 55);
      EXPECT_EQ(frame.face[centre], 0);
      EXPECT_NEAR(frame.depth[centre], 5.0, 5e-5);
      EXPECT_EQ(frame.face[frame.pixel(0, 0)], -1);
      EXPECT_TRUE(std::isinf(frame.depth[frame.pixel(0, 0)]));
      const std::map<int32_t, size_t> count = face_pixels(frame);
      for (int32_t f : {-1, 0, 1, 2, 3}) EXPECT_GT(count.count(f), 0u) << "face " << f;
      double worst = 0;  // relative depth error on the two planes z = 0 and z = -1
      for (size_t i = 0; i < frame.face.size(); ++i) {
        if (frame.face[i] == 0 || frame.face[i] == 1) {
          const double want = 5.0 + frame.face[i];
          worst = std::max(worst, std::fabs(frame.depth[i] - want) / want);
        }
      }
      EXPECT_LT(worst, 1e-5);
    }
  }
}

TEST(References, HandSceneAgrees) {
  const TriangleScene ts = triangulate(hand_scene());
  expect_agreement(ts, front_view(Projection::kPerspective), "perspective");
  expect_agreement(ts, front_view(Projection::kOrthographic), "orthographic");
  View oblique = front_view(Projection::kPerspective);
  oblique.camera.eye = {3, 2, 4};
  expect_agreement(ts, oblique, "oblique");
}

TEST(References, MesaCullsByWinding) {
  const TriangleScene ts = triangulate(hand_scene());
  const View view = front_view(Projection::kPerspective);
  MesaRenderer mesa(ts, view.width, view.height);
  const std::map<int32_t, size_t> none = face_pixels(mesa.render(view, CullMode::kNone));
  const std::map<int32_t, size_t> back = face_pixels(mesa.render(view, CullMode::kBack));
  const std::map<int32_t, size_t> front = face_pixels(mesa.render(view, CullMode::kFront));
  EXPECT_GT(none.count(3), 0u);
  EXPECT_EQ(back.count(3), 0u);  // clockwise: a back face
  EXPECT_GT(back.count(0), 0u);
  EXPECT_EQ(front.count(0), 0u);
  EXPECT_GT(front.count(3), 0u);
}

// A square whose edges run exactly through pixel centres (binary-exact coordinates, 1/64 world unit
// per pixel), split into two faces along a column of centres: the top and left edges cover, the
// bottom and right ones do not, and the shared edge's pixels go to exactly one face (DESIGN.md §1).
TEST(References, MesaFollowsTopLeftRule) {
  Mesh mesh;
  const float lo = -1 + 32.5f / 64, mid = -1 + 64.5f / 64, hi = -1 + 96.5f / 64;
  mesh.positions = {{lo, lo, 0}, {mid, lo, 0}, {hi, lo, 0}, {hi, hi, 0}, {mid, hi, 0}, {lo, hi, 0}};
  mesh.add_face({0, 1, 4, 5});
  mesh.add_face({1, 2, 3, 4});
  const TriangleScene ts = triangulate(one_mesh_scene(std::move(mesh)));
  View view;
  view.width = view.height = 128;
  view.camera.projection = Projection::kOrthographic;
  view.camera.ortho = 1;
  view.camera.near = 1;
  view.camera.far = 10;
  MesaRenderer mesa(ts, view.width, view.height);
  const Frame frame = mesa.render(view);
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      // Image row y's centre is at world y = 1 - (y + 0.5) / 64: rows 31..94 lie inside.
      const int32_t want = y < 31 || y > 94 || x < 32 || x > 95 ? -1 : x < 64 ? 0 : 1;
      ASSERT_EQ(frame.face[frame.pixel(x, y)], want) << "pixel (" << x << ", " << y << ")";
    }
  }
}

// Ids above 2^16 need all three colour bytes; 70000 triangles behind the eye come first so the
// visible grid's ids start there. The grid is turned so its edges do not line up with pixel rows.
TEST(References, IdsBeyondSixteenBits) {
  Mesh mesh;
  for (int i = 0; i < 70000; ++i) add_triangle(mesh, {0, 0, 10}, {1, 0, 10}, {0, 1, 10});
  const int n = 16;
  const float step = 3.0f / n, c = std::cos(0.3f), s = std::sin(0.3f);
  auto corner = [&](int i, int j, float z) {
    const float x = -1.5f + step * static_cast<float>(i), y = -1.5f + step * static_cast<float>(j);
    return glm::vec3(c * x - s * y, s * x + c * y, z);
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const float z = 0.05f * std::sin(static_cast<float>(i + 2 * j));
      add_triangle(mesh, corner(i, j, z), corner(i + 1, j, z), corner(i, j + 1, z));
      add_triangle(mesh, corner(i + 1, j, z), corner(i + 1, j + 1, z), corner(i, j + 1, z));
    }
  }
  const TriangleScene ts = triangulate(one_mesh_scene(std::move(mesh)));
  View view = front_view(Projection::kPerspective);
  view.width = 256;
  view.height = 256;
  MesaRenderer mesa(ts, view.width, view.height);
  const Frame gl = mesa.render(view);
  const std::map<int32_t, size_t> count = face_pixels(gl);
  for (const auto& [face, pixels] : count) {
    EXPECT_TRUE(face == -1 || (face >= 70000 && face < 70000 + 2 * n * n)) << "face " << face;
  }
  EXPECT_GT(count.size(), static_cast<size_t>(n * n));
  expect_agreement(ts, view, "grid");
}

// llvmpipe snaps vertices to 1/256 pixel, so a pixel centre within ~0.002 px of an edge between two
// faces may go either way (every disagreement seen here is that close to an edge). Their share
// falls as triangles grow on screen: at frame_bounds' framing and 400x300 it is 0.2%, so the camera
// zooms in 2x at 800x600, where it is 0.06%.
TEST(References, ArmadilloAgrees) {
  const std::string path = std::string(VSD_MESH_DIR) + "/armadillo.off";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing: run `make deps`";
  const Scene scene = load_scene(path);
  const TriangleScene ts = triangulate(scene);
  View view;
  view.width = 800;
  view.height = 600;
  view.camera = frame_bounds(scene.bounds(), 4.0 / 3.0);
  const double zoom = 2.0;
  view.camera.fovy =
      glm::degrees(2 * std::atan(std::tan(glm::radians(view.camera.fovy) / 2) / zoom));
  view.camera.ortho /= zoom;
  expect_agreement(ts, view, "armadillo perspective");
  view.camera.projection = Projection::kOrthographic;
  expect_agreement(ts, view, "armadillo orthographic");
  // From inside the bounds: the near plane cuts through the mesh.
  const Bounds b = scene.bounds();
  view.camera.projection = Projection::kPerspective;
  view.camera.fovy = 45;
  view.camera.eye = b.center() + (b.max - b.center()) * glm::dvec3(0.1, 0.3, 0.6);
  view.camera.target = b.center();
  view.camera.near = b.radius() * 0.05;
  view.camera.far = b.radius() * 3;
  expect_agreement(ts, view, "armadillo near-plane crossing");
}

}  // namespace
}  // namespace vsd
