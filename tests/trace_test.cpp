// Recursive ray tracing and supersampling in the ray caster: a shadow boundary, a mirror, a
// pass-through glass sphere (ior 1), Snell and Fresnel at an interface, an antialiased edge and
// thread independence.
#include <gtest/gtest.h>

#include <optional>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/trace.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

using test::MeshBuilder;

Frame render(const Scene& s, const View& v, const RenderOptions& o) {
  return test::render_with("raycast", s, v, o);
}

RenderOptions traced(int samples, int max_depth, int threads = 0) {
  RenderOptions o;
  o.samples = samples;
  o.max_depth = max_depth;
  o.threads = threads;
  return o;
}

// The same transfer function the tracer and vsd::shade use.
uint8_t srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  const double v =
      linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return uint8_t(std::lround(v * 255.0));
}

// A rectangle in image coordinates [x0, x1] x [y0, y1] at depth z (world z), with one material.
void add_rect(Scene& s, double x0, double y0, double x1, double y1, double z, uint32_t material) {
  MeshBuilder b;
  const uint32_t a = b.vertex(x0, y0, z), c = b.vertex(x0, y1, z), d = b.vertex(x1, y1, z),
                 e = b.vertex(x1, y0, z);
  b.face({a, c, d, e});
  test::add_mesh_object(s, b.mesh);
  s.objects.back().material = material;
}

uint32_t add_material(Scene& s, glm::vec3 color, float reflectivity = 0, float transmission = 0,
                      float ior = 1.5f) {
  Material m;
  m.name = "m" + std::to_string(s.materials.size());
  m.base_color = color;
  m.reflectivity = reflectivity;
  m.transmission = transmission;
  m.ior = ior;
  s.materials.push_back(m);
  return uint32_t(s.materials.size() - 1);
}

// pixel_view moved back so objects up to z = 30 lie in front of the eye (orthographic: the
// mapping from world x, y to pixels is unchanged).
View far_view(int w, int h) {
  View v = test::pixel_view(w, h);
  v.camera.eye.z = 40.0;
  return v;
}

TEST(RayTrace, DefaultsLeaveColourToTheCaller) {
  Scene s;
  add_rect(s, 2, 2, 8, 8, 0, add_material(s, {1, 0, 0}));
  const Frame plain = render(s, test::pixel_view(10, 10), RenderOptions{});
  EXPECT_TRUE(plain.color.empty());
  const Frame traced_frame = render(s, test::pixel_view(10, 10), traced(2, 1));
  ASSERT_EQ(traced_frame.color.size(), 100u);
  // Face ids and depth come from the pixel-centre ray, as without tracing.
  EXPECT_EQ(traced_frame.face, plain.face);
  EXPECT_EQ(traced_frame.depth, plain.depth);
}

// A square occluder at z = 5 over a ground at z = 0, the light travelling along (1, 0, -1): the
// occluder's shadow is the square moved by +5 in x. Every visible ground pixel whose centre lies in
// that square is exactly the ambient colour; every other one is fully lit.
TEST(RayTrace, ShadowBoundaryIsTheAnalyticOne) {
  Scene s;
  s.light.direction = {1, 0, -1};
  s.light.ambient = 0.2f;
  const glm::vec3 grey(0.7f);
  add_rect(s, -1, -1, 41, 41, 0, add_material(s, grey));
  add_rect(s, 5, 5, 15, 15, 5, add_material(s, {0.2f, 0.4f, 0.9f}));
  const Frame f = render(s, test::pixel_view(40, 40), traced(1, 1));
  const uint8_t shadowed = srgb(0.7 * 0.2);
  const uint8_t lit = srgb(0.7 * (0.2 + 0.8 / std::sqrt(2.0)));
  int in_shadow = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      const size_t p = f.pixel(x, y);
      if (f.face[p] != 0) continue;
      const double cx = x + 0.5, cy = y + 0.5;  // the ground point under the pixel centre
      const bool shadow = cx > 10 && cx < 20 && cy > 5 && cy < 15;
      in_shadow += shadow;
      EXPECT_EQ(f.color[p].r, shadow ? shadowed : lit) << x << "," << y;
    }
  }
  EXPECT_EQ(in_shadow, 50);  // x in (15, 20) beside the occluder, y in (5, 15)
}

// The same set-up with a transmissive occluder, then two stacked: the shadow keeps the
// transmission share of the direct light per sheet crossed (0.6, then 0.6 x 0.5), not all or none.
TEST(RayTrace, TransmissiveOccludersFilterTheShadow) {
  for (const int sheets : {1, 2}) {
    SCOPED_TRACE(sheets);
    Scene s;
    s.light.direction = {1, 0, -1};
    s.light.ambient = 0.2f;
    add_rect(s, -1, -1, 41, 41, 0, add_material(s, glm::vec3(0.7f)));
    add_rect(s, 5, 5, 15, 15, 5, add_material(s, {0.2f, 0.4f, 0.9f}, 0, 0.6f));
    if (sheets == 2) add_rect(s, 6, 5, 16, 15, 6, add_material(s, {0.9f, 0.4f, 0.2f}, 0, 0.5f));
    const Frame f = render(s, test::pixel_view(40, 40), traced(1, 2));
    const double share = sheets == 1 ? 0.6 : 0.3;
    const uint8_t filtered = srgb(0.7 * (0.2 + 0.8 / std::sqrt(2.0) * share));
    const size_t p = f.pixel(17, 10);  // ground at (17.5, 10.5): behind both sheets
    ASSERT_EQ(f.face[p], 0);
    EXPECT_EQ(f.color[p].r, filtered);
  }
}

// A mirror at z = 0 facing the camera reflects a red wall behind the camera (z = 15, which the
// camera's own rays never reach); the light comes from the side so nothing shadows the wall.
TEST(RayTrace, MirrorShowsTheColouredObject) {
  for (const float reflectivity : {1.0f, 0.0f}) {
    SCOPED_TRACE(reflectivity);
    Scene s;
    s.background = {0, 0, 0};
    s.light.direction = {3, 0, 1};
    s.light.ambient = 0.2f;
    add_rect(s, 10, 10, 30, 30, 0, add_material(s, {0.5f, 0.5f, 0.5f}, reflectivity));
    add_rect(s, -10, -10, 50, 50, 15, add_material(s, {0.9f, 0.1f, 0.1f}));
    const Frame f = render(s, test::pixel_view(40, 40), traced(1, 3));
    const double cos_red = 1 / std::sqrt(10.0);  // the wall's side facing the mirror
    const Rgba8 want = reflectivity > 0 ? Rgba8{srgb(0.9 * (0.2 + 0.8 * cos_red)),
                                                srgb(0.1 * (0.2 + 0.8 * cos_red)),
                                                srgb(0.1 * (0.2 + 0.8 * cos_red))}
                                        : Rgba8{srgb(0.5 * 0.2), srgb(0.5 * 0.2), srgb(0.5 * 0.2)};
    int mirror = 0;
    for (size_t p = 0; p < f.face.size(); ++p) {
      if (f.face[p] != 0) {
        EXPECT_EQ(f.face[p], -1);
        EXPECT_EQ(f.color[p].r, 0);
        continue;
      }
      ++mirror;
      EXPECT_EQ(f.color[p].r, want.r);
      EXPECT_EQ(f.color[p].g, want.g);
      EXPECT_EQ(f.color[p].b, want.b);
    }
    EXPECT_EQ(mirror, 400);
  }
}

// A fully transmissive sphere of ior 1 bends nothing and reflects nothing: through it the camera
// sees exactly the red | blue wall behind, as it does without the sphere.
TEST(RayTrace, GlassOfIorOneIsAPassThrough) {
  auto scene = [](bool sphere) {
    Scene s;
    s.light.direction = {1, 0, -1};  // the sphere's shadow falls at x > 30, away from it
    add_rect(s, -10, -10, 20, 50, 0, add_material(s, {0.9f, 0.1f, 0.1f}));
    add_rect(s, 20, -10, 50, 50, 0, add_material(s, {0.1f, 0.2f, 0.9f}));
    if (sphere) {
      Object o;
      o.kind = Object::Kind::kSphere;
      o.sphere.center = {20.0f, -20.0f, 20.0f};
      o.sphere.radius = 6.0f;
      o.material = add_material(s, {0.2f, 0.9f, 0.2f}, 0.0f, 1.0f, 1.0f);
      s.objects.push_back(o);
    }
    return s;
  };
  const View v = far_view(40, 40);
  const Frame with = render(scene(true), v, traced(1, 4));
  const Frame without = render(scene(false), v, traced(1, 4));
  int through = 0, red = 0, blue = 0;
  for (size_t p = 0; p < with.face.size(); ++p) {
    if (with.face[p] != 2) continue;
    ++through;
    EXPECT_EQ(with.color[p].r, without.color[p].r) << p;
    EXPECT_EQ(with.color[p].g, without.color[p].g) << p;
    EXPECT_EQ(with.color[p].b, without.color[p].b) << p;
    red += without.face[p] == 0;
    blue += without.face[p] == 1;
  }
  EXPECT_GT(through, 90);  // pi 6^2 ~ 113 pixels
  EXPECT_GT(red, 40);
  EXPECT_GT(blue, 40);
}

TEST(RayTrace, SnellFresnelAndTotalInternalReflection) {
  using raycast::refract;
  using raycast::schlick_fresnel;
  // Normal incidence: R0 = ((n1 - n2) / (n1 + n2))^2, 0.04 for glass; matched indices reflect
  // nothing; grazing incidence reflects everything.
  EXPECT_NEAR(schlick_fresnel(1.0, 1.0, 1.5), 0.04, 1e-12);
  EXPECT_NEAR(schlick_fresnel(1.0, 1.5, 1.0), 0.04, 1e-12);
  EXPECT_EQ(schlick_fresnel(0.3, 1.0, 1.0), 0.0);
  EXPECT_NEAR(schlick_fresnel(0.0, 1.0, 1.5), 1.0, 1e-12);
  // Reflectance grows with the angle of incidence.
  EXPECT_LT(schlick_fresnel(0.9, 1.0, 1.5), schlick_fresnel(0.5, 1.0, 1.5));

  const glm::dvec3 n(0, 1, 0);
  const double a = glm::radians(30.0);
  const glm::dvec3 in(std::sin(a), -std::cos(a), 0);
  // Snell: n1 sin(i) = n2 sin(t).
  const auto t = refract(in, n, 1.0, 1.5);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->x, std::sin(a) / 1.5, 1e-12);
  EXPECT_NEAR(glm::length(*t), 1.0, 1e-12);
  EXPECT_LT(t->y, 0);
  // ior 1: straight through.
  const auto same = refract(in, n, 1.0, 1.0);
  ASSERT_TRUE(same);
  EXPECT_NEAR(glm::length(*same - in), 0.0, 1e-12);
  // From glass into air beyond the critical angle (asin(1 / 1.5) = 41.8 degrees): total internal
  // reflection, and the Fresnel weight of the reflection is 1.
  const double b = glm::radians(45.0);
  const glm::dvec3 steep(std::sin(b), -std::cos(b), 0);
  EXPECT_FALSE(refract(steep, n, 1.5, 1.0));
  EXPECT_EQ(schlick_fresnel(std::cos(b), 1.5, 1.0), 1.0);
  EXPECT_TRUE(refract(in, n, 1.5, 1.0));  // 30 degrees is below the critical angle
}

// Inside a glass prism, a ray meeting the far face beyond the critical angle is reflected whole: a
// camera looking straight into a 45-degree prism of ior 1.5 (critical angle 41.8 degrees) sees the
// black background beside it, not the red wall behind; with ior 1.2 (critical angle 56.4 degrees)
// the same ray refracts out through the far face onto the wall.
TEST(RayTrace, PrismTotallyReflectsBeyondTheCriticalAngle) {
  auto centre_red = [](float ior) {
    Scene s;
    s.background = {0, 0, 0};
    s.light.ambient = 1.0f;                                                 // flat colours
    add_rect(s, -10, -10, 50, 50, 0, add_material(s, {0.9f, 0.1f, 0.1f}));  // the wall behind
    // A right prism along y: its front face at z = 20 faces the camera, its hypotenuse runs from
    // (x = 10, z = 20) to (x = 30, z = 0), so a ray entering the front straight on meets it at 45
    // degrees; reflected there, it leaves straight out of the x = 30 face into the background.
    Mesh m;
    for (const float y : {-30.0f, -10.0f}) {
      m.positions.emplace_back(10.0f, y, 20.0f);
      m.positions.emplace_back(30.0f, y, 20.0f);
      m.positions.emplace_back(30.0f, y, 0.0f);
    }
    m.add_face({0, 1, 4, 3});  // front (z = 20)
    m.add_face({1, 2, 5, 4});  // side (x = 30)
    m.add_face({2, 0, 3, 5});  // hypotenuse
    m.add_face({0, 2, 1});     // end caps
    m.add_face({3, 4, 5});
    test::add_mesh_object(s, m);
    s.objects.back().material = add_material(s, {1, 1, 1}, 0.0f, 1.0f, ior);
    const Frame f = render(s, far_view(40, 40), traced(1, 6));
    const size_t p = f.pixel(20, 20);
    EXPECT_EQ(f.face[p], 1);  // the prism's front face (face 0 is the wall)
    return int(f.color[p].r);
  };
  EXPECT_LT(centre_red(1.5f), 20);
  EXPECT_GT(centre_red(1.2f), 200);
}

// A white rectangle ending at x = 5.25 on black, with flat (ambient) light: with 4 x 4 samples the
// pixel across the edge has 1 of its 4 sample columns covered.
TEST(RayTrace, SupersamplingAnEdgeGivesAnIntermediateColour) {
  Scene s;
  s.background = {0, 0, 0};
  s.light.ambient = 1.0f;
  add_rect(s, -1, -1, 5.25, 11, 0, add_material(s, {1, 1, 1}));
  const View v = test::pixel_view(10, 10);
  const Frame one = render(s, v, traced(1, 1));
  const Frame four = render(s, v, traced(4, 0));
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(one.color[one.pixel(4, y)].r, 255);
    EXPECT_EQ(one.color[one.pixel(5, y)].r, 0);  // the centre 5.5 is outside
    EXPECT_EQ(four.color[four.pixel(4, y)].r, 255);
    EXPECT_EQ(four.color[four.pixel(5, y)].r, srgb(0.25));  // box filter in linear RGB
    EXPECT_EQ(four.color[four.pixel(6, y)].r, 0);
  }
}

TEST(RayTrace, PointLightFallsOffWithDistanceSquared) {
  Scene s;
  s.background = {0, 0, 0};
  s.light.color = {0, 0, 0};
  s.light.ambient = 0;
  s.point_lights.push_back({{20.0f, -20.0f, 10.0f}, {1, 1, 1}, 50.0f});
  add_rect(s, -1, -1, 41, 41, 0, add_material(s, {1, 1, 1}));
  const Frame f = render(s, test::pixel_view(40, 40), traced(1, 1));
  // The ground point under the light: distance 10, cos 1 -> 50 / 100 = 0.5. One pixel over it:
  // (x, y) = (20.5, 20.5) is sqrt(0.5) away sideways.
  const double d2 = 100.5;
  EXPECT_NEAR(f.color[f.pixel(20, 20)].r, srgb(50 / d2 * 10 / std::sqrt(d2)), 1);
  EXPECT_LT(f.color[f.pixel(0, 0)].r, f.color[f.pixel(20, 20)].r);
}

TEST(RayTrace, ColourDoesNotDependOnThreads) {
  Scene s;
  s.point_lights.push_back({{30.0f, -5.0f, 30.0f}, {1, 0.9f, 0.8f}, 600.0f});
  add_rect(s, -10, -10, 50, 50, 0, add_material(s, {0.8f, 0.7f, 0.3f}, 0.3f));
  for (int i = 0; i < 3; ++i) {
    Object o;
    o.kind = Object::Kind::kSphere;
    o.sphere.center = {8.0f + 12.0f * float(i), -20.0f, 8.0f};
    o.sphere.radius = 5.0f;
    o.material = add_material(s, {0.9f, 0.3f, 0.2f}, i == 0 ? 0.9f : 0.1f, i == 1 ? 0.9f : 0.0f);
    s.objects.push_back(o);
  }
  const View v = far_view(64, 48);
  const Frame one = render(s, v, traced(3, 5, 1));
  for (const int t : {2, 3, 0}) {
    const Frame many = render(s, v, traced(3, 5, t));
    ASSERT_EQ(one.color.size(), many.color.size());
    for (size_t p = 0; p < one.color.size(); ++p) {
      ASSERT_EQ(one.color[p].r, many.color[p].r) << p;
      ASSERT_EQ(one.color[p].g, many.color[p].g) << p;
      ASSERT_EQ(one.color[p].b, many.color[p].b) << p;
    }
    EXPECT_EQ(one.stats.get("trace_rays"), many.stats.get("trace_rays"));
  }
}

// Two mirrors facing each other across a diffuse sphere, lit by a point light: rays bounce
// between them up to any depth.
Scene facing_mirrors() {
  Scene s;
  s.point_lights.push_back({{0.0f, 6.0f, 4.0f}, {1, 0.9f, 0.8f}, 40.0f});
  const uint32_t mirror = add_material(s, {0.9f, 0.9f, 0.9f}, 0.9f);
  for (const double x : {-5.0, 5.0}) {
    MeshBuilder b;
    const uint32_t p = b.vertex(x, -5, -5), q = b.vertex(x, 5, -5), r = b.vertex(x, 5, 5),
                   t = b.vertex(x, -5, 5);
    if (x < 0) {  // both facing the sphere (MeshBuilder turns y over)
      b.face({p, t, r, q});
    } else {
      b.face({p, q, r, t});
    }
    test::add_mesh_object(s, b.mesh);
    s.objects.back().material = mirror;
  }
  Object o;
  o.kind = Object::Kind::kSphere;
  o.sphere.radius = 1.5f;
  o.material = add_material(s, {0.8f, 0.3f, 0.2f});
  s.objects.push_back(o);
  return s;
}

// The camera's rays go in 4 x 4 packets (one for each sample of the block's pixels), and the rays
// they spawn go with the rays of the other lanes (shadow rays to each light, refracted and
// reflected rays, level by level) where they stay close together (RayScene::coherent): the same
// colours, bit for bit, and the same ray counts as one ray at a time (packets=off). Checked at
// depths 0 to 3, one and 2 x 2 samples, for opaque scenes (any-hit shadow packets), scenes with
// glass (shadows filtered through it) and point lights, one with an infinite plane, culled, on a
// picture whose size is not a multiple of 4, on armadillo's shadow on itself, and between two
// mirrors at depth 18 (beyond the depth where packets stop). trace_rays_packed counts the rays
// that went as packets: at least the share given (about 0.8 of what this picture's size gives;
// bigger pictures are more coherent), none with packets=off.
TEST(RayTrace, PacketsGiveTheSameColoursAndCounts) {
  const std::string dir = std::string(VSD_SOURCE_DIR) + "/scenes/";
  const std::string mesh = std::string(VSD_MESH_DIR) + "/armadillo.off";
  ASSERT_TRUE(std::filesystem::exists(mesh)) << "run `make deps` to fetch CGAL's meshes";
  struct Case {
    Scene scene;
    std::vector<int> depths;
    double packed_at_least;    // the share of rays that go as packets
    std::optional<View> view;  // else the scene framed
  };
  std::vector<Case> cases;
  cases.push_back({load_scene(dir + "mirror_and_glass.json"), {0, 1, 3}, 0.4, std::nullopt});
  cases.push_back({load_scene(dir + "plane_and_spheres.json"), {0, 1, 3}, 0.25, std::nullopt});
  cases.push_back({load_scene(dir + "village.json"), {0, 1, 3}, 0.65, std::nullopt});
  cases.push_back({load_scene(dir + "csg.json"), {0, 1, 3}, 0.45, std::nullopt});
  cases.push_back({load_scene(mesh), {0, 1, 3}, 0.7, std::nullopt});
  cases.push_back({default_scene(), {0, 1, 3}, 0.65, std::nullopt});
  // From between the mirrors, looking nearly across: rays go back and forth past depth 16.
  View between;
  between.width = 141, between.height = 87;
  between.camera.eye = {4, 0, 4.5};
  between.camera.target = {-5, 0, 4};
  cases.push_back({facing_mirrors(), {18}, 0.2, between});
  for (const Case& k : cases) {
    const View v = k.view.value_or(test::framed(k.scene, 141, 87));
    // Built once for all the renders of the scene (the BVH build was most of this test's time).
    const auto tracer = make_algorithm("raycast");
    tracer->build(k.scene);
    const auto render = [&](const Scene&, const View& view, const RenderOptions& o) {
      return tracer->render(view, o);
    };
    for (const int depth : k.depths) {
      for (const int samples : {1, 2}) {
        if (depth == 0 && samples == 1) continue;  // not traced: the plain ray caster's frame
        for (const CullMode cull : {CullMode::kNone, CullMode::kBack}) {
          SCOPED_TRACE(testing::Message() << "scene " << &k - cases.data() << " depth " << depth
                                          << " samples " << samples << " cull " << int(cull));
          RenderOptions o = traced(samples, depth, 2);
          o.cull = cull;
          const Frame packets = render(k.scene, v, o);
          o.params["packets"] = "off";
          const Frame single = render(k.scene, v, o);
          ASSERT_EQ(packets.color.size(), single.color.size());
          size_t differ = 0;
          for (size_t p = 0; p < packets.color.size(); ++p) {
            differ += packets.color[p].r != single.color[p].r ||
                      packets.color[p].g != single.color[p].g ||
                      packets.color[p].b != single.color[p].b;
          }
          EXPECT_EQ(differ, 0u);
          const double rays = packets.stats.get("trace_rays");
          EXPECT_EQ(rays, single.stats.get("trace_rays"));
          EXPECT_GE(packets.stats.get("trace_rays_packed"), k.packed_at_least * rays);
          EXPECT_EQ(single.stats.get("trace_rays_packed"), 0.0);
          // Between the mirrors, rays bounce past depth 16, where the packets stop.
          if (depth > 16) {
            RenderOptions shallower = traced(samples, 16, 2);
            shallower.cull = cull;
            EXPECT_GT(rays, render(k.scene, v, shallower).stats.get("trace_rays"));
          }
        }
      }
    }
  }
}

// Progress reports rows done: serialised, increasing, ending with all rows; none for a plain
// ray-cast frame (it is quick).
TEST(RayTrace, ReportsProgressByRows) {
  Scene s;
  add_rect(s, 2, 2, 300, 200, 0, add_material(s, {1, 0, 0}, 0.5f));
  RenderOptions o = traced(2, 3, 2);
  std::vector<int> done;
  std::atomic<int> inside{0};
  bool overlapped = false;
  o.progress = [&](int k, int total) {
    overlapped = overlapped || inside.fetch_add(1) != 0;
    EXPECT_EQ(total, 240);
    done.push_back(k);
    std::this_thread::sleep_for(std::chrono::milliseconds(120));  // so more than one report
    inside.fetch_sub(1);
  };
  render(s, test::pixel_view(320, 240), o);
  EXPECT_FALSE(overlapped);
  ASSERT_FALSE(done.empty());
  EXPECT_EQ(done.back(), 240);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(std::adjacent_find(done.begin(), done.end()), done.end());  // no repeats
  done.clear();
  RenderOptions plain;
  plain.progress = o.progress;
  render(s, test::pixel_view(32, 24), plain);
  EXPECT_TRUE(done.empty());
}

// The picture does not depend on the scene's scale: secondary rays leave a surface by the error
// bound of their origin, which scales with the coordinates, not by a fixed distance. The scene
// shrunk by 1e-4 (point lights' intensities by 1e-8, so 1 / d^2 is unchanged) gives the same
// colours up to the rounding of the shrunk coordinates.
TEST(RayTrace, PictureDoesNotDependOnTheScenesScale) {
  const Scene s = load_scene(std::string(VSD_SOURCE_DIR) + "/scenes/mirror_and_glass.json");
  ASSERT_TRUE(s.camera.has_value());
  View v;
  v.width = 200, v.height = 150;
  v.camera = *s.camera;
  const Frame want = render(s, v, traced(2, 4));
  constexpr double kScale = 1e-4;
  Scene small = s;
  for (Object& o : small.objects) {
    o.transform = glm::scale(glm::mat4(1.0f), glm::vec3(float(kScale))) * o.transform;
  }
  for (PointLight& l : small.point_lights) {
    l.position *= float(kScale);
    l.intensity *= float(kScale * kScale);
  }
  View sv = v;
  sv.camera.eye *= kScale, sv.camera.target *= kScale;
  sv.camera.near *= kScale, sv.camera.far *= kScale;
  const Frame got = render(small, sv, traced(2, 4));
  size_t lsb = 0, more = 0;
  for (size_t p = 0; p < want.color.size(); ++p) {
    const int d = std::max({std::abs(want.color[p].r - got.color[p].r),
                            std::abs(want.color[p].g - got.color[p].g),
                            std::abs(want.color[p].b - got.color[p].b)});
    lsb += d == 1;
    more += d > 1;
  }
  EXPECT_LE(double(lsb), 1e-3 * double(want.color.size()));
  EXPECT_LE(double(more), 1e-4 * double(want.color.size()));
}

TEST(RayTrace, BadOptionsAreErrors) {
  Scene s;
  add_rect(s, 2, 2, 8, 8, 0, add_material(s, {1, 0, 0}));
  EXPECT_THROW(render(s, test::pixel_view(10, 10), traced(0, 0)), Error);
  EXPECT_THROW(render(s, test::pixel_view(10, 10), traced(1, -1)), Error);
}

}  // namespace
}  // namespace vsd
