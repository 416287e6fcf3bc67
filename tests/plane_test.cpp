// Infinite planes: analytic depth under a tilted camera, the horizon, culling by the side the
// normal points to, occlusion with meshes, transforms, queries, shadows in the tracer, flat
// shading, the scene's face ids and bounds, and validation (the z-buffer's refusal is in
// zbuffer_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "core/ray_generator.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/query.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

Frame render(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("raycast", s, v, o);
}

Object plane_object(glm::vec3 point = glm::vec3(0.0f), glm::vec3 normal = {0, 1, 0},
                    const glm::mat4& transform = glm::mat4(1.0f)) {
  Object o;
  o.kind = Object::Kind::kPlane;
  o.plane = {point, normal};
  o.transform = transform;
  return o;
}

View tilted_view() {
  View v;
  v.width = 160;
  v.height = 120;
  v.camera.eye = {0.5, 2.0, 3.0};
  v.camera.target = {-0.3, 0.0, -5.0};
  v.camera.fovy = 60;
  v.camera.near = 0.1;
  v.camera.far = 400;
  return v;
}

// Where the pixel centre's ray meets the plane n . (p - q) = 0: t, or NaN if parallel.
double plane_t(const PixelRay& r, const glm::dvec3& q, const glm::dvec3& n) {
  return glm::dot(n, q - r.origin) / glm::dot(n, r.direction);
}

TEST(Plane, DepthUnderATiltedCameraIsAnalytic) {
  // The plane 2y = 1 - x/4 given by a point off the origin and a normal of length != 1.
  Scene s;
  const glm::dvec3 q(2, 0.25, -1), n(0.25, 2, 0);
  s.objects.push_back(plane_object(glm::vec3(q), glm::vec3(n)));
  const View v = tilted_view();
  const Frame f = render(s, v);
  const RayGenerator rays(v);
  size_t hits = 0, misses = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const double t = plane_t(rays.at(x + 0.5, y + 0.5), q, n);
      const size_t i = f.pixel(x, y);
      if (std::fabs(t - v.camera.far) < 1e-3 * v.camera.far) continue;  // at the far plane
      if (t >= v.camera.near && t <= v.camera.far) {
        ++hits;
        ASSERT_EQ(f.face[i], 0) << x << "," << y;
        EXPECT_NEAR(f.depth[i], t, 1e-5 * t) << x << "," << y;
      } else {
        ++misses;
        ASSERT_EQ(f.face[i], -1) << x << "," << y;
        EXPECT_TRUE(std::isinf(f.depth[i]));
      }
    }
  }
  EXPECT_GT(hits, 5000u);
  EXPECT_GT(misses, 2000u);
  EXPECT_EQ(f.stats.get("planes"), 1.0);
}

TEST(Plane, HorizonIsTheMiddleRowOfALevelCamera) {
  // Looking level at eye height 1 over the ground: every row below the image's middle sees the
  // ground (the farthest, half a pixel below the middle, at t = 120 / tan(fovy / 2) ~ 208), no
  // row above it does.
  Scene s;
  s.objects.push_back(
      plane_object({0, -1, 0}, {0, 3, 0}, glm::translate(glm::mat4(1.0f), {0, 1, 0})));
  View v;
  v.width = 90;
  v.height = 120;
  v.camera.eye = {0.3, 1.0, 2.0};
  v.camera.target = {0.3, 1.0, -10.0};
  v.camera.fovy = 60;
  v.camera.near = 0.01;
  v.camera.far = 1e6;
  const Frame f = render(s, v);
  const RayGenerator rays(v);
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const size_t i = f.pixel(x, y);
      ASSERT_EQ(f.face[i], y >= v.height / 2 ? 0 : -1) << x << "," << y;
      if (f.face[i] == 0) {
        const double t = plane_t(rays.at(x + 0.5, y + 0.5), {0, 0, 0}, {0, 1, 0});
        EXPECT_NEAR(f.depth[i], t, 1e-5 * t);
      }
    }
  }
  EXPECT_NEAR(f.depth[f.pixel(0, v.height / 2)], 120 / std::tan(M_PI / 6), 1e-2);
}

TEST(Plane, CullingKeepsTheSideTheNormalPointsTo) {
  Scene s;
  s.objects.push_back(plane_object());
  View above = tilted_view(), below = tilted_view();
  below.camera.eye.y = -2.0;
  RenderOptions o;
  for (const View* v : {&above, &below}) {
    o.cull = CullMode::kNone;
    const Frame none = render(s, *v, o);
    o.cull = CullMode::kBack;
    const Frame back = render(s, *v, o);
    o.cull = CullMode::kFront;
    const Frame front = render(s, *v, o);
    const bool from_front = v == &above;
    size_t seen = 0;
    for (size_t i = 0; i < none.face.size(); ++i) {
      seen += none.face[i] == 0;
      EXPECT_EQ(back.face[i], from_front ? none.face[i] : -1);
      EXPECT_EQ(front.face[i], from_front ? -1 : none.face[i]);
    }
    EXPECT_GT(seen, 5000u);
  }
}

TEST(Plane, OccludesAndIsOccludedByMeshes) {
  // A cube floating above the ground and one buried below it. From above, the buried cube never
  // shows and the floating one shows wherever it is nearer than the ground; from below, the other
  // way round.
  Scene s;
  s.objects.push_back(plane_object());
  test::add_mesh_object(s, test::box_mesh(), glm::translate(glm::mat4(1.0f), {0, 1.5f, -2}));
  test::add_mesh_object(s, test::box_mesh(), glm::translate(glm::mat4(1.0f), {0.5f, -2.5f, -2}));
  ASSERT_EQ(s.face_count(), 13u);
  ASSERT_EQ(s.first_face_ids(), (std::vector<int32_t>{0, 1, 7}));
  Scene cubes;  // the same cubes, alone: their ids are 6 less
  test::add_mesh_object(cubes, test::box_mesh(), glm::translate(glm::mat4(1.0f), {0, 1.5f, -2}));
  test::add_mesh_object(cubes, test::box_mesh(),
                        glm::translate(glm::mat4(1.0f), {0.5f, -2.5f, -2}));
  View above = tilted_view(), below = tilted_view();
  above.camera.target = below.camera.target = {0, 0, -2};
  below.camera.eye = {0.5, -5.0, 3.0};
  for (const View* v : {&above, &below}) {
    const bool from_above = v == &above;
    const Frame f = render(s, *v), c = render(cubes, *v);
    const RayGenerator rays(*v);
    size_t cube_seen = 0, hidden = 0;
    for (int y = 0; y < v->height; ++y) {
      for (int x = 0; x < v->width; ++x) {
        const size_t i = f.pixel(x, y);
        const double t = plane_t(rays.at(x + 0.5, y + 0.5), {0, 0, 0}, {0, 1, 0});
        const bool ground = t >= v->camera.near && t <= v->camera.far;
        const int32_t cube = c.face[i] < 0 ? -1 : c.face[i] + 1;
        if (cube >= 0 && (!ground || c.depth[i] < t)) {
          ++cube_seen;
          ASSERT_EQ(f.face[i], cube) << x << "," << y;
          EXPECT_EQ(f.depth[i], c.depth[i]);
          EXPECT_EQ(cube < 7, from_above);  // only the cube on the camera's side
        } else if (ground) {
          hidden += cube >= 0;
          ASSERT_EQ(f.face[i], 0) << x << "," << y;
          EXPECT_NEAR(f.depth[i], t, 1e-5 * t);
        } else {
          EXPECT_EQ(f.face[i], -1);
        }
      }
    }
    EXPECT_GT(cube_seen, 500u);
    EXPECT_GT(hidden, 500u);
  }
}

TEST(Plane, QueriesSeeTheTransformedPlane) {
  // The object plane x + y = 0 stretched by 2 along x is X / 2 + Y = 0: normal (1/2, 1, 0),
  // carried by the inverse transpose (the transformed (1, 1, 0) would be wrong).
  Scene s;
  s.objects.push_back(
      plane_object({0, 0, 0}, {1, 1, 0},
                   glm::scale(glm::translate(glm::mat4(1.0f), {0, 0, 3}), glm::vec3(2, 1, 1))));
  const SceneQuery q(s);
  const RayHit h = q.first_hit({{1, 4, 0}, {0, -1, 0}});
  ASSERT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, 4.5, 1e-6);  // (1, -0.5, 0): 1/2 - 1/2 = 0
  EXPECT_NEAR(glm::length(h.normal - glm::normalize(glm::dvec3(0.5, 1, 0))), 0.0, 1e-6);
  EXPECT_EQ(h.barycentric, glm::dvec2(0.0));
  // From behind too (queries do not cull); parallel rays miss; tmax counts.
  EXPECT_EQ(q.first_hit({{1, -4, 0}, {0, 1, 0}}).face, 0);
  EXPECT_FALSE(q.first_hit({{0, 1, 0}, {-2, 1, 0}}).hit());
  EXPECT_TRUE(q.occluded({{1, 4, 0}, {0, -1, 0}, 0, 4.5}));
  EXPECT_FALSE(q.occluded({{1, 4, 0}, {0, -1, 0}, 0, 4.4}));
  EXPECT_FALSE(q.occluded({{1, 4, 0}, {0, -1, 0}, 4.6, 10}));  // tnear counts too
  EXPECT_FALSE(q.line_of_sight({1, 4, 0}, {1, -4, 0}));
  EXPECT_TRUE(q.line_of_sight({1, 4, 0}, {-3, 4, 7}));
}

TEST(Plane, TracedGroundShowsTheShadowOfASphere) {
  // Light straight down on a sphere of radius 1 at height 2: the ground is in shadow within radius
  // 1 of the origin (ambient only) and fully lit (cos = 1) elsewhere.
  Scene s;
  s.objects.push_back(plane_object());
  Object ball;
  ball.kind = Object::Kind::kSphere;
  ball.sphere = {{0, 2, 0}, 1};
  s.objects.push_back(ball);
  s.light.direction = {0, -1, 0};
  View v;
  v.width = 120;
  v.height = 90;
  v.camera.eye = {0, 6, 6};
  v.camera.target = {0, 0, 0};
  v.camera.fovy = 50;
  v.camera.far = 100;
  RenderOptions o;
  o.max_depth = 1;
  const Frame f = render(s, v, o);
  auto srgb = [](double linear) {
    const double c =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255));
  };
  const double base = Material{}.base_color.r, ambient = s.light.ambient;
  const RayGenerator rays(v);
  size_t shadowed = 0, lit = 0;
  for (int y = 0; y < v.height; ++y) {
    for (int x = 0; x < v.width; ++x) {
      const size_t i = f.pixel(x, y);
      if (f.face[i] != 0) continue;
      const PixelRay r = rays.at(x + 0.5, y + 0.5);
      const glm::dvec3 p = r.origin + plane_t(r, {0, 0, 0}, {0, 1, 0}) * r.direction;
      const double from_axis = std::hypot(p.x, p.z);
      if (std::fabs(from_axis - 1) < 0.05) continue;
      const bool shadow = from_axis < 1;
      (shadow ? shadowed : lit) += 1;
      EXPECT_EQ(f.color[i].r, srgb(base * (shadow ? ambient : 1.0))) << x << "," << y;
    }
  }
  EXPECT_GT(shadowed, 100u);
  EXPECT_GT(lit, 1000u);
}

TEST(Plane, FlatShadingLightsItByItsWorldNormal) {
  // The plane y = x stretched by 2 along x is X = 2Y, world normal (-1, 2, 0) / sqrt(5) by the
  // inverse transpose (the stretched (-1, 1, 0) would be another). The viewer below sees its
  // underside, (1, -2, 0) / sqrt(5), which light travelling up meets at cos = 2 / sqrt(5).
  Scene s;
  s.objects.push_back(plane_object({0, 0, 0}, {-1, 1, 0}, glm::scale(glm::mat4(1.0f), {2, 1, 1})));
  s.light.direction = {0, 1, 0};
  View v = tilted_view();
  v.camera.eye = {3, -3, 4};
  v.camera.target = {0, 0, 0};
  Frame f = render(s, v);
  shade(f, s, v, ShadeMode::kLambert);
  auto srgb = [](double linear) {
    const double c =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255));
  };
  const double ambient = s.light.ambient, cos = 2 / std::sqrt(5.0);
  const uint8_t expected = srgb(Material{}.base_color.r * (ambient + (1 - ambient) * cos));
  size_t seen = 0;
  for (size_t i = 0; i < f.face.size(); ++i) {
    if (f.face[i] != 0) continue;
    ++seen;
    ASSERT_EQ(f.color[i].r, expected);
  }
  EXPECT_GT(seen, 5000u);
}

TEST(Plane, SceneCountsOneFaceAndLeavesPlanesOutOfTheBounds) {
  Scene s;
  s.objects.push_back(plane_object());
  EXPECT_TRUE(s.bounds().empty());
  EXPECT_EQ(s.face_count(), 1u);
  EXPECT_TRUE(s.has(Object::Kind::kPlane));
  Object ball;
  ball.kind = Object::Kind::kSphere;
  s.objects.push_back(ball);
  s.objects.push_back(plane_object({0, 5, 0}));
  EXPECT_EQ(s.face_count(), 3u);
  EXPECT_EQ(s.first_face_ids(), (std::vector<int32_t>{0, 1, 2}));
  const Bounds b = s.bounds();
  EXPECT_EQ(b.min, glm::dvec3(-1));
  EXPECT_EQ(b.max, glm::dvec3(1));
  // Two planes, one each side of the camera: ids in object order.
  View v = tilted_view();
  v.camera.eye = {0, 1, 3};
  v.camera.target = {0, 1, -3};
  const Frame f = render(s, v);
  EXPECT_EQ(f.face[f.pixel(80, 119)], 0);
  EXPECT_EQ(f.face[f.pixel(80, 0)], 2);
}

TEST(Plane, BadPlanesAreErrorsOrDocumentedMisses) {
  Scene s;
  s.objects.push_back(plane_object({0, 0, 0}, {0, 0, 0}));
  try {
    validate(s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "object 0: plane point and normal must be finite, and the normal not zero");
  }
  s.objects[0].plane = {{0, std::nanf(""), 0}, {0, 1, 0}};
  EXPECT_THROW(validate(s), Error);
  // The ray caster is not the validator: a plane it cannot place is skipped and counted.
  s.objects.push_back(plane_object({0, 0, 0}, {0, 0, 0}));
  s.objects.push_back(plane_object({0, 0, 0}, {0, 1, 0}, glm::mat4(0.0f)));  // singular
  const Frame f = render(s, tilted_view());
  EXPECT_EQ(f.stats.get("primitives_skipped"), 3.0);
  EXPECT_EQ(f.stats.get("planes"), 0.0);
  for (int32_t id : f.face) EXPECT_EQ(id, -1);
}

}  // namespace
}  // namespace vsd
