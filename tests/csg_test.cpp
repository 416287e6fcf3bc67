// CSG in the ray caster: analytic dimples, holes and lenses, unions against separate objects, mesh
// leaves against box leaves, rays that start inside, nested transforms, culling, face numbering,
// validation and scene JSON errors, and the z-buffer's refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/ray_scene.hpp"
#include "core/ray_generator.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

using Op = CsgNode::Op;
using raycast::CsgBound;
using raycast::Cull;
using raycast::Hit;
using raycast::kFlip;
using raycast::make_ray;

Frame render(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("raycast", s, v, o);
}

CsgNode sphere_leaf(glm::vec3 c, float r, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = Op::kSphere;
  n.sphere = {c, r};
  n.transform = t;
  return n;
}

CsgNode box_leaf(glm::vec3 lo, glm::vec3 hi, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = Op::kBox;
  n.min = lo;
  n.max = hi;
  n.transform = t;
  return n;
}

CsgNode mesh_leaf(uint32_t mesh) {
  CsgNode n;
  n.op = Op::kMesh;
  n.mesh = mesh;
  return n;
}

CsgNode op(Op o, uint32_t left, uint32_t right, const glm::mat4& t = glm::mat4(1.0f)) {
  CsgNode n;
  n.op = o;
  n.left = left;
  n.right = right;
  n.transform = t;
  return n;
}

Object csg(std::vector<CsgNode> nodes, const glm::mat4& t = glm::mat4(1.0f)) {
  Object o;
  o.kind = Object::Kind::kCsg;
  o.csg.nodes = std::move(nodes);
  o.transform = t;
  return o;
}

// Two leaves combined: nodes {op, left, right}.
Object csg2(Op o, CsgNode left, CsgNode right, const glm::mat4& t = glm::mat4(1.0f)) {
  return csg({op(o, 1, 2), std::move(left), std::move(right)}, t);
}

// A rectangle facing +z at depth z, in image coordinates (pixel_view), as one mesh object.
void add_rect(Scene& s, double x0, double y0, double x1, double y1, double z) {
  test::MeshBuilder b;
  b.face({b.vertex(x0, y0, z), b.vertex(x0, y1, z), b.vertex(x1, y1, z), b.vertex(x1, y0, z)});
  test::add_mesh_object(s, b.mesh);
}

// The far root of the ray o + t d on the sphere (c, r); NaN if the line misses it.
double far_root(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r) {
  const glm::dvec3 f = o - c;
  const double a = glm::dot(d, d), b = glm::dot(f, d), disc = b * b - a * (glm::dot(f, f) - r * r);
  return disc < 0 ? std::nan("") : (-b + std::sqrt(disc)) / a;
}

double near_root(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r) {
  const glm::dvec3 f = o - c;
  const double a = glm::dot(d, d), b = glm::dot(f, d), disc = b * b - a * (glm::dot(f, f) - r * r);
  return disc < 0 ? std::nan("") : (-b - std::sqrt(disc)) / a;
}

// For every pixel whose answer is clear (expected() gives the face and depth, or face -2 where a
// pixel lies too near a boundary to call), the frame agrees; returns how many pixels showed each
// face.
std::map<int32_t, int> expect_frame(
    const Frame& f, const View& v,
    const std::function<std::pair<int32_t, double>(const glm::dvec3& o, const glm::dvec3& d)>&
        expected) {
  const RayGenerator rays(v);
  std::map<int32_t, int> seen;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const PixelRay r = rays.at(x + 0.5, y + 0.5);
      const auto [face, depth] = expected(r.origin, r.direction);
      if (face == -2) continue;
      const size_t p = f.pixel(x, y);
      ++seen[face];
      EXPECT_EQ(f.face[p], face) << "pixel " << x << "," << y;
      if (face >= 0) {
        EXPECT_NEAR(f.depth[p], depth, 2e-6 * depth) << "pixel " << x << "," << y;
      } else {
        EXPECT_TRUE(std::isinf(f.depth[p]));
      }
    }
  }
  return seen;
}

// The dimple scene: a quad far behind (face 0), then the box [2, 38] x [-28, -2] x [-12, 0]
// (faces 1..6: -x +x -y +y -z +z) minus the sphere of radius 10 centred on its front face (face
// 7). In pixel_view(40, 30) coordinates world (x, y) is image (x, -y).
const glm::dvec3 kDimpleCentre(20, -15, 0);
constexpr double kDimpleRadius = 10;

Scene dimple_scene() {
  Scene s;
  add_rect(s, -100, -100, 140, 130, -50);
  s.objects.push_back(csg2(Op::kDifference, box_leaf({2, -28, -12}, {38, -2, 0}),
                           sphere_leaf(glm::vec3(kDimpleCentre), float(kDimpleRadius))));
  return s;
}

std::pair<int32_t, double> dimple_expected(const glm::dvec3& o, const glm::dvec3& d) {
  const double t_front = -o.z / d.z;  // the plane z = 0
  const glm::dvec3 p = o + t_front * d;
  const double edge =
      std::min({std::fabs(p.x - 2), std::fabs(p.x - 38), std::fabs(p.y + 28), std::fabs(p.y + 2)});
  const double rho = glm::length(glm::dvec2(p - kDimpleCentre));
  if (edge < 1e-3 || std::fabs(rho - kDimpleRadius) < 1e-3) return {-2, 0};
  if (p.x < 2 || p.x > 38 || p.y < -28 || p.y > -2) return {0, (-50 - o.z) / d.z};
  if (rho > kDimpleRadius) return {6, t_front};
  // Inside the dimple: the sphere's far side, which lies inside the box.
  return {7, far_root(o, d, kDimpleCentre, kDimpleRadius)};
}

View perspective(int w, int h, glm::dvec3 eye, glm::dvec3 target, double fovy) {
  View v;
  v.width = w;
  v.height = h;
  v.camera.eye = eye;
  v.camera.target = target;
  v.camera.fovy = fovy;
  v.camera.near = 1;
  v.camera.far = 200;
  return v;
}

TEST(Csg, BoxMinusSphereShowsTheAnalyticDimple) {
  const Scene s = dimple_scene();
  ASSERT_EQ(s.face_count(), 8u);
  const View ortho = test::pixel_view(40, 30);
  auto seen = expect_frame(render(s, ortho), ortho, dimple_expected);
  EXPECT_GT(seen[7], 250);  // pi 10^2 ~ 314 pixels
  EXPECT_GT(seen[6], 300);
  EXPECT_GT(seen[0], 100);
  const View persp = perspective(80, 60, {20, -15, 30}, {20, -15, 0}, 70);
  seen = expect_frame(render(s, persp), persp, dimple_expected);
  EXPECT_GT(seen[7], 500);  // pi (10 x 1.43 pixels)^2 ~ 640
  EXPECT_GT(seen[6], 1000);
  EXPECT_GT(seen[0], 100);
  // Back-face culling keeps the dimple: the subtracted sphere's inside is a front face of the
  // result.
  RenderOptions back;
  back.cull = CullMode::kBack;
  expect_frame(render(s, persp, back), persp, dimple_expected);
}

// Flat shading: the box's front face is one colour; the dimple, a sphere leaf, is shaded per
// pixel from its normal (darker towards its rim, where it turns from the light).
TEST(Csg, LambertShadingLightsTheDimplePerPixel) {
  Scene s = dimple_scene();
  s.light.direction = {0, 0, -1};
  s.light.ambient = 0;
  const View v = test::pixel_view(40, 30);
  Frame f = render(s, v);
  shade(f, s, v, ShadeMode::kLambert);
  const Rgba8 face = f.color[f.pixel(4, 4)], centre = f.color[f.pixel(20, 15)],
              rim = f.color[f.pixel(28, 15)];
  ASSERT_EQ(f.face[f.pixel(4, 4)], 6);
  ASSERT_EQ(f.face[f.pixel(28, 15)], 7);
  EXPECT_EQ(f.color[f.pixel(35, 25)].r, face.r);
  EXPECT_EQ(centre.r, face.r);  // the dimple's bottom faces the light as the face does
  EXPECT_LT(rim.r + 20, centre.r);
}

TEST(Csg, FrontCullingShowsTheResultsBackFaces) {
  // Every ray into the box leaves it through its back face z = -12 (face 5, depth 22), the
  // first boundary that faces away; the quad behind faces the camera and is culled.
  RenderOptions front;
  front.cull = CullMode::kFront;
  const View v = test::pixel_view(40, 30);
  auto seen = expect_frame(render(dimple_scene(), v, front), v,
                           [](const glm::dvec3& o, const glm::dvec3& d) {
                             const auto [face, depth] = dimple_expected(o, d);
                             if (face == -2) return std::pair<int32_t, double>{-2, 0};
                             if (face == 0) return std::pair<int32_t, double>{-1, 0};
                             return std::pair<int32_t, double>{5, 22};
                           });
  EXPECT_GT(seen[5], 700);
}

// A box 4 deep minus a sphere of radius 8 centred 2 inside it: a round hole of radius sqrt(60)
// through which the quad behind shows; and minus a long box: a square hole whose walls (the
// subtracted box's faces, inside out) show in perspective.
TEST(Csg, HolesRightThroughShowWhatIsBehind) {
  const glm::dvec3 c(20, -15, -2);
  Scene round;
  add_rect(round, 0, 0, 40, 30, -30);
  round.objects.push_back(
      csg2(Op::kDifference, box_leaf({2, -28, -4}, {38, -2, 0}), sphere_leaf(glm::vec3(c), 8)));
  const View v = test::pixel_view(40, 30);
  auto seen = expect_frame(render(round, v), v, [&](const glm::dvec3& o, const glm::dvec3&) {
    const double rho2 = glm::dot(glm::dvec2(o - c), glm::dvec2(o - c));
    if (std::fabs(rho2 - 60) < 1e-2) return std::pair<int32_t, double>{-2, 0};
    const bool in_box = o.x > 2 && o.x < 38 && o.y > -28 && o.y < -2;
    if (in_box && rho2 > 60) return std::pair<int32_t, double>{6, 10};
    return std::pair<int32_t, double>{0, 40};
  });
  EXPECT_GT(seen[0], 150);  // the hole alone is pi 60 ~ 188 pixels

  Scene square;
  add_rect(square, -100, -100, 140, 130, -30);
  square.objects.push_back(csg2(Op::kDifference, box_leaf({2, -28, -4}, {38, -2, 0}),
                                box_leaf({14, -21, -10}, {26, -9, 10})));
  const View persp = perspective(80, 60, {20, -15, 30}, {20, -15, 0}, 60);
  seen = expect_frame(render(square, persp), persp, [](const glm::dvec3& o, const glm::dvec3& d) {
    const double t0 = -o.z / d.z;
    const glm::dvec3 p = o + t0 * d;
    auto near = [](double a, double b) { return std::fabs(a - b) < 1e-3; };
    if (near(p.x, 2) || near(p.x, 38) || near(p.y, -28) || near(p.y, -2) || near(p.x, 14) ||
        near(p.x, 26) || near(p.y, -21) || near(p.y, -9)) {
      return std::pair<int32_t, double>{-2, 0};
    }
    if (p.x < 2 || p.x > 38 || p.y < -28 || p.y > -2) return std::pair<int32_t, double>{0, 60};
    if (p.x < 14 || p.x > 26 || p.y < -21 || p.y > -9) return std::pair<int32_t, double>{6, t0};
    // In the hole: the first wall (faces 7..10 are the hole's -x +x -y +y) above z = -4, else
    // the quad below.
    std::pair<int32_t, double> best{0, (-30 - o.z) / d.z};
    double second = best.second;
    const double walls[4] = {14, 26, -21, -9};
    for (int k = 0; k < 4; ++k) {
      const int axis = k / 2;
      const double t = (walls[k] - o[axis]) / d[axis];
      if (t <= t0 || o.z + t * d.z < -4) continue;
      if (t < best.second) {
        second = best.second;
        best = {7 + k, t};
      } else {
        second = std::min(second, t);
      }
    }
    if (near(o.z + best.second * d.z, -4) || near(best.second, second)) {
      return std::pair<int32_t, double>{-2, 0};  // a rim or a corner of the hole
    }
    return best;
  });
  EXPECT_GT(seen[0], 100);
  for (int wall = 7; wall <= 10; ++wall) EXPECT_GT(seen[wall], 10) << wall;
}

// Two spheres of radius 5 centred 4 either side of z = 0: their intersection is a lens whose
// rim, the silhouette, has radius 3; its front is the far sphere's near side.
TEST(Csg, IntersectionOfTwoSpheresIsALensOfTheAnalyticRadius) {
  const glm::dvec3 a(20, -15, 4), b(20, -15, -4);
  Scene s;
  s.objects.push_back(
      csg2(Op::kIntersection, sphere_leaf(glm::vec3(a), 5), sphere_leaf(glm::vec3(b), 5)));
  auto lens = [&](bool back) {
    return [&, back](const glm::dvec3& o, const glm::dvec3& d) {
      const glm::dvec3 p = o + (-o.z / d.z) * d;
      const double rho = glm::length(glm::dvec2(p - a));
      if (std::fabs(rho - 3) < 1e-3) return std::pair<int32_t, double>{-2, 0};
      if (rho > 3) return std::pair<int32_t, double>{-1, 0};
      return back ? std::pair<int32_t, double>{0, far_root(o, d, a, 5)}
                  : std::pair<int32_t, double>{1, near_root(o, d, b, 5)};
    };
  };
  const View ortho = test::pixel_view(40, 30);
  auto seen = expect_frame(render(s, ortho), ortho, lens(false));
  EXPECT_GT(seen[1], 20);  // pi 3^2 ~ 28 pixels
  RenderOptions front;
  front.cull = CullMode::kFront;
  expect_frame(render(s, ortho, front), ortho, lens(true));
  const View persp = perspective(80, 60, {20, -15, 30}, {20, -15, 0}, 30);
  seen = expect_frame(render(s, persp), persp, lens(false));
  EXPECT_GT(seen[1], 300);
}

TEST(Csg, UnionOfOverlappingSpheresEqualsTheSpheresApart) {
  const Sphere s1{{15, -15, 0}, 6}, s2{{24, -15, -2}, 5};
  Scene together;
  together.objects.push_back(
      csg2(Op::kUnion, sphere_leaf(s1.center, s1.radius), sphere_leaf(s2.center, s2.radius)));
  Scene apart;
  for (const Sphere& sp : {s1, s2}) {
    Object o;
    o.kind = Object::Kind::kSphere;
    o.sphere = sp;
    apart.objects.push_back(o);
  }
  const View v = perspective(80, 60, {10, -5, 30}, {20, -15, 0}, 50);
  const Frame a = render(together, v), b = render(apart, v);
  int covered[2] = {0, 0};
  for (size_t p = 0; p < a.face.size(); ++p) {
    ASSERT_EQ(a.face[p], b.face[p]) << p;
    ASSERT_EQ(a.depth[p], b.depth[p]) << p;
    if (a.face[p] >= 0) ++covered[a.face[p]];
  }
  EXPECT_GT(covered[0], 300);
  EXPECT_GT(covered[1], 100);
}

// A cube mesh leaf (faces in the box's order) gives the box leaf's frame: the same ids, the same
// depth up to float rounding. Both as the left operand and as the subtracted one (a sphere of
// radius 1.3 minus the cube leaves six caps, seen through the openings at the cube's corners);
// under a mirroring transform too, and with the mesh wound inside out (taken as the solid it
// encloses).
TEST(Csg, ClosedMeshLeafMatchesTheAnalyticBox) {
  const glm::mat4 place = glm::rotate(glm::scale(glm::mat4(1.0f), glm::vec3(1.5f, 1.0f, 1.2f)),
                                      0.7f, glm::normalize(glm::vec3(1, 2, 0.5f)));
  const View v = perspective(96, 72, {3.1, 2.3, 5.2}, {0, 0, 0}, 40);
  for (int variant = 0; variant < 6; ++variant) {
    const bool subtract_cube = variant % 2 == 1, mirror = variant / 2 == 1,
               inside_out = variant / 2 == 2;
    SCOPED_TRACE(variant);
    auto scene = [&](bool mesh) {
      Scene s;
      s.meshes.push_back(test::box_mesh());
      if (inside_out) {
        Mesh& m = s.meshes[0];
        for (size_t f = 0; f < m.face_count(); ++f) {
          std::reverse(m.indices.begin() + m.face_offsets[f],
                       m.indices.begin() + m.face_offsets[f + 1]);
        }
      }
      const CsgNode cube = mesh ? mesh_leaf(0) : box_leaf(glm::vec3(-1), glm::vec3(1));
      const glm::mat4 t = mirror ? glm::scale(place, {-1, 1, 1}) : place;
      s.objects.push_back(subtract_cube
                              ? csg2(Op::kDifference, sphere_leaf({0, 0, 0}, 1.3f), cube, t)
                              : csg2(Op::kDifference, cube, sphere_leaf({0.6f, 0.5f, 1}, 0.7f), t));
      validate(s);
      return s;
    };
    const Frame box = render(scene(false), v), mesh = render(scene(true), v);
    std::map<int32_t, int> seen;
    for (size_t p = 0; p < box.face.size(); ++p) {
      ASSERT_EQ(mesh.face[p], box.face[p]) << p;
      if (box.face[p] < 0) continue;
      ++seen[box.face[p]];
      EXPECT_NEAR(mesh.depth[p], box.depth[p], 1e-5 * box.depth[p]) << p;
    }
    // The sphere (face 6 after the cube, or 0 before it) and at least two of the cube's faces.
    const int32_t sphere = subtract_cube ? 0 : 6;
    EXPECT_GT(seen[sphere], 300);
    int cube_faces = 0;
    for (const auto& [face, n] : seen) cube_faces += face != sphere && n > 50;
    EXPECT_GE(cube_faces, subtract_cube ? 3 : 2);
  }
}

// A CGAL mesh of 52 000 triangles as the only leaf gives the mesh object's frame (its own BVH,
// so it is usable); minus a sphere, the sphere's inside shows where it cuts.
TEST(Csg, RealMeshLeafAgreesWithTheMeshObject) {
  const std::string path = std::string(VSD_MESH_DIR) + "/armadillo.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
  Scene plain = load_scene(path);
  View v = test::framed(plain, 160, 120);
  const Frame want = render(plain, v);
  Scene solid = plain;
  solid.objects[0] = csg({mesh_leaf(0)});
  const Frame got = render(solid, v);
  size_t covered = 0, same = 0;
  for (size_t p = 0; p < want.face.size(); ++p) {
    if (want.face[p] < 0) {
      EXPECT_EQ(got.face[p], -1);
      continue;
    }
    ++covered;
    same += got.face[p] == want.face[p];
  }
  EXPECT_GT(covered, 2000u);
  EXPECT_GE(double(same), 0.9999 * double(covered));

  // A sphere around the surface point seen at the middle of the picture.
  const size_t middle = want.pixel(v.width / 2, v.height / 2);
  ASSERT_GE(want.face[middle], 0);
  const PixelRay r = RayGenerator(v).at(v.width / 2 + 0.5, v.height / 2 + 0.5);
  const glm::dvec3 at = r.origin + double(want.depth[middle]) * r.direction;
  const auto faces = int32_t(plain.meshes[0].face_count());
  solid.objects[0] = csg2(Op::kDifference, mesh_leaf(0),
                          sphere_leaf(glm::vec3(at), float(0.1 * plain.bounds().radius())));
  const Frame cut = render(solid, v);
  size_t inside = 0;
  for (int32_t f : cut.face) inside += f == faces;
  EXPECT_GT(inside, 40u);
}

// Rays aimed at every vertex of a real mesh from a few directions all hit it, as a plain object
// and as a CSG leaf (minus a sphere far away, so the result is the mesh): a leaf mesh is traversed
// with the scene's own traversal, so it has no cracks the plain mesh has not.
TEST(Csg, RaysAtEveryVertexOfAMeshLeafHit) {
  for (const char* name : {"armadillo.off", "bunny00.off"}) {
    const std::string path = std::string(VSD_MESH_DIR) + "/" + name;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing: run `make deps`";
    const Scene plain = load_scene(path);
    const Bounds b = plain.bounds();
    const double r = b.radius();
    Scene solid = plain;
    solid.objects[0] =
        csg2(Op::kDifference, mesh_leaf(0),
             sphere_leaf(glm::vec3(b.center() + glm::dvec3(10 * r, 0, 0)), float(0.5 * r)));
    // Along the vertex normal (area weighted), inwards, and tilted from it: rays that enter the
    // mesh at the vertex.
    const Mesh& m = plain.meshes[0];
    std::vector<glm::dvec3> normal(m.positions.size(), glm::dvec3(0.0));
    for (size_t f = 0; f < m.face_count(); ++f) {
      const uint32_t* v = m.indices.data() + m.face_offsets[f];
      const glm::dvec3 a(m.positions[v[0]]), e1 = glm::dvec3(m.positions[v[1]]) - a,
                                             e2 = glm::dvec3(m.positions[v[2]]) - a;
      for (size_t k = 0; k < m.face_size(f); ++k) normal[v[k]] += glm::cross(e1, e2);
    }
    std::vector<Ray> rays;
    for (size_t i = 0; i < m.positions.size(); ++i) {
      if (glm::length(normal[i]) == 0) continue;
      const glm::dvec3 n = glm::normalize(normal[i]);
      const glm::dvec3 t1 = glm::normalize(
          glm::cross(n, std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
      const glm::dvec3 t2 = glm::cross(n, t1);
      for (const glm::dvec3& d : {-n, -n + 0.4 * t1, -n - 0.3 * t1 + 0.3 * t2, -n - 0.4 * t2}) {
        const glm::dvec3 u = glm::normalize(d);
        rays.push_back({glm::dvec3(m.positions[i]) - 4 * r * u, u});  // world = mesh positions
      }
    }
    for (const Scene* s : {&plain, static_cast<const Scene*>(&solid)}) {
      std::vector<int32_t> face(rays.size());
      SceneQuery(*s).first_hit(rays, {.face = face});
      const auto missed = std::count(face.begin(), face.end(), -1);
      EXPECT_EQ(missed, 0) << name << (s == &plain ? " as a mesh object" : " as a CSG leaf")
                           << ", of " << rays.size() << " rays";
    }
  }
}

TEST(Csg, IntervalsFollowTheCombinationTable) {
  // Boxes A = [0, 2] and B = [1, 3] in x (surfaces 0..5 the left leaf's, 6..11 the right's),
  // along the line y = z = 0.5 from x = 1.5: t = x - 1.5 on the whole line.
  const CsgNode a = box_leaf({0, 0, 0}, {2, 1, 1}), b = box_leaf({1, 0, 0}, {3, 1, 1});
  struct Case {
    Object object;
    std::vector<CsgBound> want;
  };
  const std::vector<Case> cases = {
      {csg2(Op::kUnion, a, b), {{-1.5, 0}, {1.5, 7}}},
      {csg2(Op::kIntersection, a, b), {{-0.5, 6}, {0.5, 1}}},
      {csg2(Op::kDifference, a, b), {{-1.5, 0}, {-0.5, 6 | kFlip}}},
      {csg2(Op::kDifference, b, a), {{0.5, 7 | kFlip}, {1.5, 1}}},
      // Touching boxes merge; a box minus itself is empty.
      {csg2(Op::kUnion, box_leaf({0, 0, 0}, {1, 1, 1}), box_leaf({1, 0, 0}, {2, 1, 1})),
       {{-1.5, 0}, {0.5, 7}}},
      {csg2(Op::kDifference, a, a), {}},
      // A - (B - A) = A; (A u B) - A = [2, 3].
      {csg({op(Op::kDifference, 1, 2), a, op(Op::kDifference, 3, 4), b, a}), {{-1.5, 0}, {0.5, 1}}},
      {csg({op(Op::kDifference, 1, 4), op(Op::kUnion, 2, 3), a, b, a}),
       {{0.5, 13 | kFlip}, {1.5, 7}}},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    Scene s;
    s.objects.push_back(cases[i].object);
    validate(s);
    raycast::RayScene rs;
    rs.build(s);
    std::vector<CsgBound> got;
    if (rs.csg().size() == 1) {
      rs.csg().intervals(make_ray({1.5f, 0.5f, 0.5f}, {1, 0, 0}, 0, Cull::kNone), 0, got);
    }
    ASSERT_EQ(got.size(), cases[i].want.size());
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_NEAR(got[k].t, cases[i].want[k].t, 1e-12) << k;
      EXPECT_EQ(got[k].sub, cases[i].want[k].sub) << k;
    }
  }
}

// Lines exactly through a mesh leaf's edges, a vertex and a quad's diagonal cross it once in and
// once out (the watertight test's tie rule), so the cube is one interval.
TEST(Csg, MeshLeafLinesThroughEdgesAndVerticesCountOnce) {
  Scene s;
  s.meshes.push_back(test::box_mesh());
  s.objects.push_back(csg({mesh_leaf(0)}));
  raycast::RayScene rs;
  rs.build(s);
  struct Line {
    glm::vec3 o, d;
    double enter, leave;
  };
  const Line lines[] = {{{3, 3, 0.3f}, {-1, -1, 0}, 2, 4},   // two opposite edges
                        {{-3, -3, -3}, {1, 1, 1}, 2, 4},     // two opposite vertices
                        {{0, 0, 5}, {0, 0, -1}, 4, 6},       // the +z and -z quads' diagonals
                        {{0.25f, 1, 4}, {0, 0, -1}, 3, 5}};  // along the +y face: on its boundary
  for (const Line& l : lines) {
    std::vector<CsgBound> got;
    rs.csg().intervals(make_ray(l.o, l.d, 0, Cull::kNone), 0, got);
    if (l.o.y == 1) {  // a line in a face's plane touches no inside: either nothing or the face
      EXPECT_TRUE(got.empty() || got.size() == 2);
      continue;
    }
    ASSERT_EQ(got.size(), 2u) << l.o.x;
    EXPECT_NEAR(got[0].t, l.enter, 1e-6);
    EXPECT_NEAR(got[1].t, l.leave, 1e-6);
  }
}

// Lines from inside a mesh leaf find its crossings behind their origin as well as ahead: the
// cube's faces are flat boxes in its BVH, and a flat box behind the origin is met only when its
// (negative) far distance is widened towards +inf.
TEST(Csg, MeshLeafLinesFromInsideFindCrossingsBehind) {
  Scene s;
  s.meshes.push_back(test::box_mesh());
  s.objects.push_back(csg({mesh_leaf(0)}));
  raycast::RayScene rs;
  rs.build(s);
  const glm::vec3 o(0.1f, 0.2f, 0.3f);
  for (const glm::vec3 d : {glm::vec3(0.2f, 0.1f, 1), glm::vec3(-1, 0.3f, 0.2f),
                            glm::vec3(0.1f, -1, -0.2f), glm::vec3(0, 0, -1)}) {
    // The analytic slab interval of the cube [-1, 1]^3 along o + t d.
    double enter = -INFINITY, leave = INFINITY;
    for (int k = 0; k < 3; ++k) {
      if (d[k] == 0) continue;
      const double a = (-1 - double(o[k])) / d[k], b = (1 - double(o[k])) / d[k];
      enter = std::max(enter, std::min(a, b));
      leave = std::min(leave, std::max(a, b));
    }
    std::vector<CsgBound> got;
    rs.csg().intervals(make_ray(o, d, 0, Cull::kNone), 0, got);
    ASSERT_EQ(got.size(), 2u) << d.x << "," << d.y << "," << d.z;
    EXPECT_NEAR(got[0].t, enter, 1e-6);
    EXPECT_NEAR(got[1].t, leave, 1e-6);
  }
}

// Rays exactly on a boundary get the documented answers, never a crash: a tangent line meets no
// inside (zero-length intervals vanish), an operand unioned with itself shows the left one's
// faces, and a line in the plane of the face two touching boxes share meets neither.
TEST(Csg, TangentAndCoincidentSurfacesHaveDocumentedOutcomes) {
  auto first = [](const Object& o, glm::vec3 org, glm::vec3 dir, Hit& h) {
    Scene s;
    s.objects.push_back(o);
    raycast::RayScene rs;
    rs.build(s);
    h = Hit{};
    raycast::RayCounts counts;
    const bool found = rs.intersect<false>(make_ray(org, dir, 0, Cull::kNone), h, counts);
    return found ? rs.face_of(h) : -1;
  };
  Hit h;
  const CsgNode ball = sphere_leaf({0, 0, 0}, 1), unit = box_leaf({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(first(csg({ball}), {-5, 1, 0}, {1, 0, 0}, h), -1);      // tangent at (0, 1, 0)
  EXPECT_EQ(first(csg({ball}), {-5, 0.999f, 0}, {1, 0, 0}, h), 0);  // just inside it
  EXPECT_EQ(first(csg2(Op::kUnion, unit, unit), {0.5f, 0.5f, 5}, {0, 0, -1}, h), 5);
  EXPECT_FLOAT_EQ(h.t, 4);
  const Object touching = csg2(Op::kUnion, unit, box_leaf({1, 0, 0}, {2, 1, 1}));
  EXPECT_EQ(first(touching, {1, 0.5f, 5}, {0, 0, -1}, h), -1);
  EXPECT_EQ(first(touching, {1.001f, 0.5f, 5}, {0, 0, -1}, h), 6 + 5);
}

TEST(Csg, RaysStartingInsideAreClassifiedByTheWholeLine) {
  // The cube [-1, 1]^3 minus a sphere of radius 0.5 on its +z face; faces 0..5, sphere 6.
  Scene s;
  s.objects.push_back(
      csg2(Op::kDifference, box_leaf(glm::vec3(-1), glm::vec3(1)), sphere_leaf({0, 0, 1}, 0.5f)));
  raycast::RayScene rs;
  rs.build(s);
  auto first = [&](glm::vec3 o, glm::vec3 d, Hit& h) {
    h = Hit{};
    raycast::RayCounts counts;
    return rs.intersect<false>(make_ray(o, d, 0, Cull::kNone), h, counts);
  };
  Hit h;
  // From inside the material out through +x: the result's outward normal points along the ray.
  ASSERT_TRUE(first({0, 0, 0}, {1, 0, 0}, h));
  EXPECT_NEAR(h.t, 1, 1e-6);
  EXPECT_EQ(rs.face_of(h), 1);
  EXPECT_NEAR(rs.normal(h, {1, 0, 0}).x, 1, 1e-9);
  // From inside the dimple (outside the result) down into the material: the sphere's surface,
  // its normal turned inside out, facing the ray.
  ASSERT_TRUE(first({0, 0, 0.9f}, {0, 0, -1}, h));
  EXPECT_NEAR(h.t, 0.4, 1e-6);
  EXPECT_EQ(rs.face_of(h), 6);
  EXPECT_NEAR(rs.normal(h, {0, 0, 0.5}).z, 1, 1e-9);
  // Up out of the dimple: nothing (the sphere's far side is outside the box).
  EXPECT_FALSE(first({0, 0, 0.9f}, {0, 0, 1}, h));
  // Sideways inside the material, under the dimple, through the sphere's cavity: the cavity's
  // wall, leaving the material (normal along the ray, i.e. the sphere's inward normal).
  ASSERT_TRUE(first({-0.9f, 0, 0.8f}, {1, 0, 0}, h));
  const double x = -std::sqrt(0.25 - 0.04);
  EXPECT_NEAR(h.t, x + 0.9, 1e-6);
  EXPECT_EQ(rs.face_of(h), 6);
  EXPECT_NEAR(rs.normal(h, {x, 0, 0.8}).x, -x / 0.5, 1e-6);
}

// Transforms compose object * node * leaf (each node's to its parent's): a unit sphere scaled by
// 2 (leaf), moved by (5, 0, 0) (its parent union), then scaled by 2 and moved by (2, -26, 0)
// (the object) is centred at (12, -26, 0) with radius 4; a box leaf moved and turned 90 degrees
// about z has its x and y extents swapped.
TEST(Csg, NestedTransformsCompose) {
  const glm::mat4 object = glm::scale(glm::translate(glm::mat4(1.0f), {2, -26, 0}), glm::vec3(2));
  const glm::mat4 node = glm::translate(glm::mat4(1.0f), {5, 0, 0});
  const glm::mat4 leaf = glm::scale(glm::mat4(1.0f), glm::vec3(2));
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 0, 1});
  Scene s;
  s.objects.push_back(csg({op(Op::kUnion, 1, 2, node), sphere_leaf({0, 0, 0}, 1, leaf),
                           box_leaf({-1, -3, -1}, {1, 3, 1}, glm::translate(turn, {0, -5, 0}))},
                          object));
  // Sphere: world centre (2, -26, 0) + 2 (5, 0, 0) = (12, -26, 0), radius 4. Box: rotated, its
  // extents become x in [-3, 3], y in [-1, 1], centred at node (5, 0) + turn (0, -5) = (5 + 5,
  // 0), then object: centre (2 + 20, -26), half extents (6, 2, 2).
  const glm::dvec3 c(12, -26, 0);
  const View v = test::pixel_view(40, 40);
  auto seen = expect_frame(render(s, v), v, [&](const glm::dvec3& o, const glm::dvec3&) {
    const double rho = glm::length(glm::dvec2(o - c));
    const bool box_x = std::fabs(o.x - 22) < 6, box_y = std::fabs(o.y + 26) < 2;
    if (std::fabs(rho - 4) < 1e-3 || std::fabs(std::fabs(o.x - 22) - 6) < 1e-3 ||
        std::fabs(std::fabs(o.y + 26) - 2) < 1e-3) {
      return std::pair<int32_t, double>{-2, 0};
    }
    const double sphere = rho < 4 ? 10 - std::sqrt(16 - rho * rho) : INFINITY;
    const double box = box_x && box_y ? 8 : INFINITY;
    if (std::isinf(sphere) && std::isinf(box)) return std::pair<int32_t, double>{-1, 0};
    // The box's +z face (its leaf face 5, face id 1 + 5) after the sphere's one face.
    return sphere < box ? std::pair<int32_t, double>{0, sphere}
                        : std::pair<int32_t, double>{6, box};
  });
  EXPECT_GT(seen[0], 30);
  EXPECT_GT(seen[6], 30);
}

// A glass slab of ior 1.5 cut out of a box (box minus box) refracts as the same slab as a mesh:
// the cut face, the subtracted box's bottom turned inside out, must face up for the rays to
// enter and leave right.
TEST(Csg, RefractionThroughACsgSlabMatchesTheMesh) {
  auto scene = [](bool as_csg) {
    Scene s;
    Material glass;
    glass.name = "glass";
    glass.transmission = 0.9f;
    glass.ior = 1.5f;
    s.materials.push_back(glass);
    Material red, blue;
    red.name = "red";
    red.base_color = {0.9f, 0.1f, 0.1f};
    blue.name = "blue";
    blue.base_color = {0.1f, 0.2f, 0.9f};
    s.materials.push_back(red);
    s.materials.push_back(blue);
    // A striped floor below: red and blue strips.
    for (int k = 0; k < 8; ++k) {
      add_rect(s, -20 + 10 * k, -20, -10 + 10 * k, 60, -6);
      s.objects.back().material = 2 + uint32_t(k % 2);
    }
    // The slab x, y in [5, 35] x [-25, -5], z in [-4, -1].
    if (as_csg) {
      s.objects.push_back(csg2(Op::kDifference, box_leaf({5, -25, -4}, {35, -5, 0}),
                               box_leaf({0, -30, -1}, {40, 0, 5})));
    } else {
      s.meshes.push_back(test::box_mesh({5, -25, -4}, {35, -5, -1}));
      Object o;
      o.mesh = uint32_t(s.meshes.size() - 1);
      s.objects.push_back(o);
    }
    s.objects.back().material = 1;
    return s;
  };
  RenderOptions o;
  o.max_depth = 4;
  const View v = perspective(64, 48, {12, -8, 20}, {20, -15, -3}, 60);
  const Frame a = render(scene(true), v, o), b = render(scene(false), v, o);
  int differ = 0, glass = 0;
  for (size_t p = 0; p < a.color.size(); ++p) {
    glass += a.face[p] >= 8;
    const int d =
        std::max({std::abs(a.color[p].r - b.color[p].r), std::abs(a.color[p].g - b.color[p].g),
                  std::abs(a.color[p].b - b.color[p].b)});
    differ += d > 2;
  }
  EXPECT_GT(glass, 1000);
  EXPECT_LE(differ, 10);  // pixels whose refracted ray grazes a strip edge
}

TEST(Csg, FaceIdsCountLeavesAcrossObjects) {
  Scene s;
  test::MeshBuilder two;
  two.face({two.vertex(1, 1), two.vertex(1, 4), two.vertex(4, 4), two.vertex(4, 1)});
  two.face({two.vertex(5, 1), two.vertex(5, 4), two.vertex(8, 4), two.vertex(8, 1)});
  test::add_mesh_object(s, two.mesh);    // faces 0, 1
  s.meshes.push_back(test::box_mesh());  // mesh 1
  // union(box, difference(cube mesh, sphere)): box 2..7, cube 8..13, sphere 14.
  s.objects.push_back(csg({op(Op::kUnion, 1, 2), box_leaf({-8, -1.5f, -1}, {-4, 1.5f, 0}),
                           op(Op::kDifference, 3, 4), mesh_leaf(1), sphere_leaf({0, 0, 5}, 0.5f)},
                          glm::translate(glm::mat4(1.0f), {18, -2.5f, 0})));
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{23, -2.5f, 0}, 1.2f};
  s.objects.push_back(ball);  // face 15
  validate(s);
  EXPECT_EQ(s.first_face_ids(), (std::vector<int32_t>{0, 2, 15}));
  EXPECT_EQ(s.face_count(), 16u);
  const std::vector<CsgLeaf> leaves = s.objects[1].csg.leaves(s.meshes);
  ASSERT_EQ(leaves.size(), 3u);
  EXPECT_EQ(leaves[1].node, 3u);
  EXPECT_EQ(leaves[1].first_face, 6u);
  EXPECT_EQ(leaves[2].first_face, 12u);
  const Frame f = render(s, test::pixel_view(26, 5));
  EXPECT_EQ(f.face[f.pixel(2, 2)], 0);
  EXPECT_EQ(f.face[f.pixel(6, 2)], 1);
  EXPECT_EQ(f.face[f.pixel(12, 2)], 2 + 5);  // the box's +z face
  EXPECT_EQ(f.face[f.pixel(18, 2)], 8 + 5);  // the cube's +z face
  EXPECT_EQ(f.face[f.pixel(23, 2)], 15);     // the sphere after the CSG object
  EXPECT_EQ(f.stats.get("csg_objects"), 1.0);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Csg, ValidationNamesTheObjectNodeAndReason) {
  auto open_mesh = [] {
    Mesh m = test::box_mesh();
    m.name = "open";
    m.indices.resize(m.face_offsets[5]);
    m.face_offsets.pop_back();
    m.face_material.pop_back();
    return m;
  };
  struct Case {
    std::function<void(Scene&)> edit;
    std::string expected;
  };
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Case> cases = {
      {[](Scene& s) { s.objects[1].csg.nodes.clear(); }, "object 1: csg tree has no nodes"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].op = Op(9); },
       "object 1: csg node 0: unknown operation 9"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].left = 0; },
       "object 1: csg node 0 (difference): child 0 must be a later node (parents come first; "
       "nodes (0..2))"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].right = 1; },
       "object 1: csg node 0 (difference): node 1 is already the child of node 0 (a tree shares "
       "no nodes)"},
      {[](Scene& s) {
         s.objects[1].csg.nodes.push_back(sphere_leaf({0, 0, 0}, 1));
       },
       "object 1: csg node 3 is not reachable from the root"},
      {[](Scene& s) { s.objects[1].csg.nodes[0].material = 0; },
       "object 1: csg node 0 (difference): only leaves have a material"},
      {[](Scene& s) { s.objects[1].csg.nodes[2].material = 3; },
       "object 1: csg node 2 (sphere): material 3 out of range (0..0)"},
      {[](Scene& s) { s.objects[1].csg.nodes[2].sphere.radius = 0; },
       "object 1: csg node 2 (sphere): radius must be finite and > 0 (got 0.000000)"},
      {[=](Scene& s) { s.objects[1].csg.nodes[2].sphere.center.y = inf; },
       "object 1: csg node 2 (sphere): centre is not finite"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].min.z = 2; },
       "object 1: csg node 1 (box): min (-1.000000, -1.000000, 2.000000) must be below max "
       "(1.000000, 1.000000, 1.000000) in every coordinate"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].max.x = std::nanf(""); },
       "object 1: csg node 1 (box): a corner is not finite"},
      {[=](Scene& s) { s.objects[1].csg.nodes[1].transform[3][0] = inf; },
       "object 1: csg node 1 (box): transform is not finite"},
      {[](Scene& s) { s.objects[1].csg.nodes[1].transform[2][2] = 0; },
       "object 1: csg node 1 (box): transform is singular"},
      {[](Scene& s) { s.objects[1].csg.nodes[1] = mesh_leaf(7); },
       "object 1: csg node 1 (mesh): mesh 7 out of range (0..1)"},
      {[&](Scene& s) {
         s.meshes[1] = open_mesh();
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'open'): edge 4->6 of face 0 has no opposite 6->4 (the mesh "
       "is not closed)"},
      {[](Scene& s) {
         // Face 5 (+z) wound the wrong way round.
         std::reverse(s.meshes[1].indices.begin() + s.meshes[1].face_offsets[5],
                      s.meshes[1].indices.end());
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'cube'): edge 6->7 is in faces 3 and 5 the same way round "
       "(inconsistent orientation)"},
      {[](Scene& s) {
         s.meshes[1].indices[1] = s.meshes[1].indices[0];
         s.objects[1].csg.nodes[1] = mesh_leaf(1);
       },
       "object 1: csg node 1 (mesh 1 'cube'): face 0 repeats corner 0 (a zero-length edge)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    Scene s;
    add_rect(s, 0, 0, 1, 1, 0);
    s.meshes.push_back(test::box_mesh());
    s.objects.push_back(
        csg2(Op::kDifference, box_leaf(glm::vec3(-1), glm::vec3(1)), sphere_leaf({0, 0, 1}, 0.5f)));
    EXPECT_EQ(error_of([&] { validate(s); }), "(no error)");
    c.edit(s);
    EXPECT_EQ(error_of([&] { validate(s); }), c.expected);
  }
}

class CsgJsonTest : public test::ScratchDirTest {
 protected:
  // A scene with a cube mesh, a one-face mesh 'tri', a material and one object.
  std::string scene(const std::string& object) {
    return write("scene.json", R"({
      "meshes": {
        "cube": {"positions": [[-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1],
                               [-1, -1, 1], [1, -1, 1], [-1, 1, 1], [1, 1, 1]],
                 "faces": [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3],
                           [0, 2, 3, 1], [4, 5, 7, 6]]},
        "flipped": {"positions": [[-1, -1, -1], [1, -1, -1], [-1, 1, -1], [1, 1, -1],
                                  [-1, -1, 1], [1, -1, 1], [-1, 1, 1], [1, 1, 1]],
                    "faces": [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3],
                              [0, 2, 3, 1], [6, 7, 5, 4]]},
        "tri": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 2]]}
      },
      "materials": {"red": {"base_color": [1, 0, 0]}},
      "objects": [)" + object + "]}");
  }
};

TEST_F(CsgJsonTest, TreesReadInTheOrderWritten) {
  const Scene s = load_scene(scene(R"({"csg": {"difference": [
      {"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "material": "red"},
      {"sphere": {"center": [0, 0, 1], "radius": 0.5}, "transform": {"translate": [0, 0, 1]}},
      {"union": [{"mesh": "cube"}, {"sphere": {"center": [0, 0, 0], "radius": 1}}],
       "transform": {"scale": 0.5}}]},
    "transform": {"translate": [3, 0, 0]}, "material": "red"})"));
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_EQ(o.kind, Object::Kind::kCsg);
  EXPECT_EQ(o.material, 1u);
  EXPECT_EQ(glm::vec3(o.transform[3]), glm::vec3(3, 0, 0));
  // (box - sphere) - union(cube, sphere): the leaves in the order written.
  const std::vector<CsgLeaf> leaves = o.csg.leaves(s.meshes);
  ASSERT_EQ(leaves.size(), 4u);
  const Op order[] = {Op::kBox, Op::kSphere, Op::kMesh, Op::kSphere};
  const size_t first[] = {0, 6, 7, 13};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(o.csg.nodes[leaves[k].node].op, order[k]) << k;
    EXPECT_EQ(leaves[k].first_face, first[k]) << k;
  }
  EXPECT_EQ(s.face_count(), 14u);
  EXPECT_EQ(o.csg.nodes[0].op, Op::kDifference);
  EXPECT_EQ(o.csg.nodes[o.csg.nodes[0].left].op, Op::kDifference);
  EXPECT_EQ(o.csg.nodes[leaves[0].node].material, 1u);
  EXPECT_EQ(leaves[1].to_object[3][2], 1.0);
  EXPECT_EQ(leaves[2].to_object[0][0], 0.5);
  EXPECT_EQ(o.csg.nodes[leaves[2].node].mesh, 0u);
}

TEST_F(CsgJsonTest, ErrorsNameTheElement) {
  const std::string box = R"({"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}})";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"csg": 3})", "objects[0].csg: expected an object, got number"},
      {R"({"csg": {}})",
       "objects[0].csg: missing required field: one of 'union', 'intersection', 'difference', "
       "'sphere', 'box', 'mesh'"},
      {R"({"csg": {"cylinder": {}}})",
       "objects[0].csg.cylinder: unknown field (expected one of: union, intersection, "
       "difference, sphere, box, mesh, transform, material)"},
      {R"({"csg": {"sphere": {"center": [0, 0, 0], "radius": 1}, )" + box.substr(1) + "}",
       "objects[0].csg: give only one of 'sphere', 'box'"},
      {R"({"csg": {"union": {}}})",
       "objects[0].csg.union: expected an array of operands, got object"},
      {R"({"csg": {"union": [)" + box + "]}}",
       "objects[0].csg.union: needs at least 2 operands (got 1)"},
      {R"({"csg": {"difference": [)" + box +
           R"(, {"sphere": {"center": [0, 0, 0], "radius": 0}}]}})",
       "objects[0].csg.difference[1].sphere.radius: must be > 0"},
      {R"({"csg": {"difference": [)" + box + R"(, {"sphere": {"radius": 1}}]}})",
       "objects[0].csg.difference[1].sphere: missing required field 'center'"},
      {R"({"csg": {"box": {"min": [0, 2, 0], "max": [1, 1, 1]}}})",
       "objects[0].csg.box.max[1]: must be greater than min[1] (2.000000)"},
      {R"({"csg": {"box": {"max": [1, 1, 1]}}})",
       "objects[0].csg.box: missing required field 'min'"},
      {R"({"csg": {"box": {"min": ["a", 0, 0], "max": [1, 1, 1]}}})",
       "objects[0].csg.box.min[0]: expected a number, got string"},
      {R"({"csg": {"box": {"min": [0, 0, 0], "max": [1, 1, 1], "size": 2}}})",
       "objects[0].csg.box.size: unknown field (expected one of: min, max)"},
      {R"({"csg": {"mesh": "teapot"}})",
       "objects[0].csg.mesh: unknown mesh 'teapot' (known: cube, flipped, tri)"},
      {R"({"csg": {"intersection": [)" + box + R"(, {"mesh": "tri"}]}})",
       "objects[0].csg.intersection[1].mesh: mesh 'tri' does not bound a solid: edge 0->1 of "
       "face 0 has no opposite 1->0 (the mesh is not closed)"},
      {R"({"csg": {"mesh": "flipped"}})",
       "objects[0].csg.mesh: mesh 'flipped' does not bound a solid: edge 6->7 is in faces 3 and 5 "
       "the same way round (inconsistent orientation)"},
      {R"({"csg": {"union": [)" + box + R"(, {"mesh": "cube", "material": "gold"}]}})",
       "objects[0].csg.union[1].material: unknown material 'gold' (known: default, red)"},
      {R"({"csg": {"union": [)" + box + ", " + box + R"(], "material": "red"}})",
       "objects[0].csg.material: unknown field (expected one of: union, transform)"},
      {R"({"csg": {"union": [)" + box + R"(, {"mesh": "cube", "transform": {"scale": 0}}]}})",
       "objects[0].csg.union[1].transform.scale: must not be zero"},
      {R"({"csg": )" + box + R"(, "mesh": "cube"})",
       "objects[0]: give exactly one of 'mesh', 'sphere', 'plane', 'csg'"},
  };
  for (const auto& [object, expected] : cases) {
    SCOPED_TRACE(object);
    const std::string path = scene(object);
    EXPECT_EQ(error_of([&] { load_scene(path); }), path + ": " + expected);
  }
}

// The documented scene loads and renders, the same for any thread count.
TEST(Csg, DocumentedSceneLoadsAndRenders) {
  const Scene s = load_scene(std::string(VSD_SOURCE_DIR) + "/scenes/csg.json");
  EXPECT_TRUE(s.has(Object::Kind::kCsg));
  View v;
  v.width = 64;
  v.height = 48;
  v.camera = *s.camera;
  RenderOptions one, three;
  one.threads = 1;
  three.threads = 3;
  one.max_depth = three.max_depth = 2;
  const Frame f = render(s, v, one), g = render(s, v, three);
  size_t covered = 0;
  for (size_t p = 0; p < f.face.size(); ++p) {
    covered += f.face[p] >= 0;
    EXPECT_EQ(f.face[p], g.face[p]);
    EXPECT_EQ(f.depth[p], g.depth[p]);
    EXPECT_EQ(f.color[p].r, g.color[p].r);
  }
  EXPECT_GT(covered, 500u);
}

}  // namespace
}  // namespace vsd
