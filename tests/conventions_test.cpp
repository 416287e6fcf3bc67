// Conventions every algorithm obeys (docs/conventions.md), checked for each one the registry has.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <optional>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

class Conventions : public testing::TestWithParam<std::string> {};

// Culling honours the winding as seen: pixel coordinates run y down, so down-right-up is
// counter-clockwise to the viewer, a front face.
TEST_P(Conventions, CullingHonoursWindingAsSeen) {
  test::MeshBuilder b;
  b.face({b.vertex(2, 2), b.vertex(2, 8), b.vertex(8, 8), b.vertex(8, 2)});      // front
  b.face({b.vertex(12, 2), b.vertex(18, 2), b.vertex(18, 8), b.vertex(12, 8)});  // back
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const View v = test::pixel_view(20, 10);
  RenderOptions o;
  o.cull = CullMode::kBack;
  Frame f = test::render_with(GetParam(), s, v, o);
  EXPECT_EQ(f.face[f.pixel(5, 5)], 0);
  EXPECT_EQ(f.face[f.pixel(15, 5)], -1);
  o.cull = CullMode::kFront;
  f = test::render_with(GetParam(), s, v, o);
  EXPECT_EQ(f.face[f.pixel(5, 5)], -1);
  EXPECT_EQ(f.face[f.pixel(15, 5)], 1);
  o.cull = CullMode::kNone;
  f = test::render_with(GetParam(), s, v, o);
  EXPECT_EQ(f.face[f.pixel(5, 5)], 0);
  EXPECT_EQ(f.face[f.pixel(15, 5)], 1);
}

// A square facing the eye, centred on the view axis at view depth `depth`, `side` wide.
Scene square_at(double depth, double side) {
  Mesh m;
  const auto h = float(side / 2), z = float(-depth);
  m.positions = {{-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}};
  m.add_face({0, 1, 2, 3});
  Scene s;
  test::add_mesh_object(s, m);
  return s;
}

View looking_down_z(double near, double far, double fovy, int size = 64) {
  View v;
  v.width = v.height = size;
  v.camera.eye = {0, 0, 0};
  v.camera.target = {0, 0, -1};
  v.camera.fovy = fovy;
  v.camera.near = near;
  v.camera.far = far;
  return v;
}

size_t covered(const Frame& f) {
  return size_t(std::count_if(f.face.begin(), f.face.end(), [](int32_t id) { return id >= 0; }));
}

// Every depth format the algorithm stores depth in, or just the default for one without a buffer.
std::vector<DepthFormat> formats_of(const std::string& algo) {
  const std::vector<DepthFormat>& f = algorithm_info(algo).capabilities.depth_formats;
  return f.empty() ? std::vector<DepthFormat>{RenderOptions{}.depth_format} : f;
}

// A face well inside the far plane is drawn, however close to 1 its window z rounds: a depth
// buffer cleared to a value a fragment can reach would drop it.
TEST_P(Conventions, FacesInsideTheFarPlaneAreDrawn) {
  const Scene s = square_at(4e5, 4e5 * 0.0155);
  const View v = looking_down_z(0.01, 1e6, 1.0);
  const size_t expected = covered(test::render_with("raycast", s, v));
  ASSERT_GT(expected, 1000u);
  for (DepthFormat fmt : formats_of(GetParam())) {
    RenderOptions o;
    o.depth_format = fmt;
    EXPECT_EQ(covered(test::render_with(GetParam(), s, v, o)), expected) << int(fmt);
  }
}

// Triangles whose planes pass (to rounding) through the eye: seen edge-on they cover no pixel
// centre, or after snapping a few, but never with a depth outside the triangle's own.
Scene edge_on_triangles(int n) {
  Mesh m;
  uint32_t seed = 12345;
  auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return double(seed >> 8) / double(1u << 24);
  };
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 p(rnd() * 8 - 4, rnd() * 8 - 4, -10 - rnd() * 10);
    const glm::dvec3 q = p + glm::dvec3(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5);
    const glm::dvec3 r = p * (0.8 + 0.4 * rnd()) + (q - p) * (rnd() - 0.5);  // in plane(eye, p, q)
    const auto base = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {glm::vec3(p), glm::vec3(q), glm::vec3(r)});
    m.add_face({base, base + 1, base + 2});
  }
  Scene s;
  test::add_mesh_object(s, m);
  return s;
}

// A pixel's depth lies on its face: within the face's depth range (and the near and far planes),
// to float rounding.
void expect_depth_on_face(const Scene& s, const View& v, const Frame& f) {
  const auto range = test::face_depth_ranges(s, v.camera);
  size_t bad = 0;
  for (size_t p = 0; p < f.face.size(); ++p) {
    if (f.face[p] < 0) continue;
    const auto [lo, hi] = range[size_t(f.face[p])];
    const double d = f.depth[p], tol = 1e-6 * hi;
    if (!(d >= std::max(lo, v.camera.near) - tol && d <= std::min(hi, v.camera.far) + tol)) ++bad;
  }
  EXPECT_EQ(bad, 0u) << "of " << covered(f) << " covered pixels";
}

TEST_P(Conventions, EdgeOnFacesGetTheirOwnDepth) {
  const Scene s = edge_on_triangles(3000);
  const View v = looking_down_z(0.5, 100, 50, 400);
  expect_depth_on_face(s, v, test::render_with(GetParam(), s, v));
}

// `pixels_covered`, where an algorithm reports it, counts the pixels a face is visible in.
TEST_P(Conventions, PixelsCoveredCountsVisiblePixels) {
  const std::pair<Scene, View> cases[] = {
      {square_at(4e5, 4e5 * 0.0155), looking_down_z(0.01, 1e6, 1.0)},
      {edge_on_triangles(3000), looking_down_z(0.5, 100, 50, 400)},
      {default_scene(), test::framed(default_scene(), 64, 48)}};
  for (const auto& [s, v] : cases) {
    const Frame f = test::render_with(GetParam(), s, v);
    if (!f.stats.has("pixels_covered")) continue;
    EXPECT_EQ(f.stats.get("pixels_covered"), double(covered(f)));
  }
}

// What an algorithm's capabilities say it cannot draw is refused in one line naming the object and
// the algorithms that can; what they say it can draw renders.
TEST_P(Conventions, CapabilitiesDecideWhichPrimitivesAreDrawn) {
  const Capabilities& caps = algorithm_info(GetParam()).capabilities;
  const std::tuple<Object::Kind, bool, std::string> kinds[] = {
      {Object::Kind::kSphere, caps.spheres, "an analytic sphere"},
      {Object::Kind::kPlane, caps.planes, "an infinite plane"},
      {Object::Kind::kCsg, caps.csg, "a CSG object"}};
  for (const auto& [kind, drawn, what] : kinds) {
    Scene s = square_at(10, 4);
    Object o;
    o.kind = kind;
    o.sphere = {{0, 0, 0}, 3};
    o.plane = {{0, 0, -10}, {0, 0, 1}};
    if (kind == Object::Kind::kCsg) o.csg.nodes.push_back(CsgNode{});     // a unit sphere leaf
    o.transform = glm::translate(glm::mat4(1.0f), glm::vec3(6, 0, -20));  // beside the square
    s.objects.push_back(o);
    auto a = make_algorithm(GetParam());
    if (drawn) {
      a->build(s);
      const Frame f = a->render(looking_down_z(0.5, 100, 60), {});
      EXPECT_GT(std::count(f.face.begin(), f.face.end(), 1), 0) << what;
      continue;
    }
    try {
      a->build(s);
      ADD_FAILURE() << what << ": expected an error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(GetParam() + ": the scene has " + what + " (object 1)"),
                std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("algorithms that can: "), std::string::npos);
    }
  }
}

// Options an algorithm does not honour are refused by name, never silently ignored.
TEST_P(Conventions, OptionsTheAlgorithmDoesNotHonourAreRefused) {
  const Capabilities& caps = algorithm_info(GetParam()).capabilities;
  auto a = make_algorithm(GetParam());
  const View v = looking_down_z(0.5, 100, 60);
  EXPECT_THROW(a->render(v, {}), Error) << "render before build";
  a->build(square_at(10, 4));
  const auto refused = [&](const RenderOptions& o, const std::string& flag) {
    try {
      a->render(v, o);
      return false;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(flag, 0), 0u) << e.what();
      return true;
    }
  };
  RenderOptions o;
  o.samples = 2;
  EXPECT_EQ(refused(o, "--samples"), !caps.supersampling);
  o = {};
  o.max_depth = 1;
  EXPECT_EQ(refused(o, "--max-depth"), !caps.ray_tracing);
  o = {};
  o.vector_output = true;
  EXPECT_EQ(refused(o, "--svg"), !caps.vector_output);
  for (DepthFormat fmt : kDepthFormats) {
    o = {};
    o.depth_format = fmt;
    const std::vector<DepthFormat> ok = formats_of(GetParam());
    EXPECT_EQ(refused(o, "--depth-format"), std::find(ok.begin(), ok.end(), fmt) == ok.end());
  }
  o = {};
  o.params["no-such-option"] = "1";
  EXPECT_TRUE(refused(o, "--option no-such-option"));
  for (const AlgorithmOption& own : caps.options) {
    for (const std::string& value : own.choices) {
      o = {};
      o.params[own.name] = value;
      EXPECT_FALSE(refused(o, "--option")) << own.name << "=" << value;
    }
    o.params[own.name] = "not-a-choice";
    EXPECT_TRUE(refused(o, "--option " + own.name));
  }
}

// Far from the origin and at large scales (offsets and extents up to 1e6) the picture stays the
// one at the origin, up to the float rounding of the corners, and every algorithm agrees with the
// ray caster on it.
TEST_P(Conventions, LargeCoordinatesGiveTheSamePicture) {
  const Scene base = test::small_default_scene();
  const View base_view = test::framed(base, 320, 240);
  const size_t base_covered = covered(test::render_with(GetParam(), base, base_view));
  const std::pair<double, double> cases[] = {{1e6, 1}, {0, 1e5}, {1e6, 1e5}, {-1e6, 1e5}};
  for (const auto& [offset, scale] : cases) {
    Scene s = base;
    const glm::dmat4 move =
        glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(offset)), glm::dvec3(scale));
    for (Object& o : s.objects) o.transform = glm::mat4(move * glm::dmat4(o.transform));
    const View v = test::framed(s, 320, 240);
    const Frame ours = test::render_with(GetParam(), s, v);
    const Frame rays = test::render_with("raycast", s, v);
    size_t either = 0, same = 0;
    for (size_t p = 0; p < ours.face.size(); ++p) {
      if (ours.face[p] < 0 && rays.face[p] < 0) continue;
      ++either;
      same += ours.face[p] == rays.face[p];
    }
    SCOPED_TRACE("offset " + std::to_string(offset) + ", scale " + std::to_string(scale));
    EXPECT_GE(double(same), 0.995 * double(either));
    EXPECT_NEAR(double(covered(ours)), double(base_covered), 0.02 * double(base_covered));
  }
}

// The scene scaled by s and moved by offset: transforms in double,
// rounded to float as a scene file's would be.
Scene scaled(const Scene& base, double s, double offset) {
  Scene out = base;
  const glm::dmat4 move =
      glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(offset)), glm::dvec3(s));
  for (Object& o : out.objects) o.transform = glm::mat4(move * glm::dmat4(o.transform));
  return out;
}

// Pixels covered in either frame, and of those the ones with the same face.
std::pair<size_t, size_t> agreement(const Frame& a, const Frame& b) {
  size_t either = 0, same = 0;
  for (size_t p = 0; p < a.face.size(); ++p) {
    if (a.face[p] < 0 && b.face[p] < 0) continue;
    ++either;
    same += a.face[p] == b.face[p];
  }
  return {either, same};
}

// At every scale from 1e-30 to 1e30, at the origin and far from it relative to the scene's size,
// with the camera framed automatically and given explicitly (the unit scene's, scaled), every
// algorithm draws its own picture of the unit scene and agrees with the ray caster.
TEST_P(Conventions, ExtremeScalesGiveTheSamePicture) {
  const Scene base = test::small_default_scene();
  const View base_view = test::framed(base, 160, 120);
  const Frame base_ours = test::render_with(GetParam(), base, base_view);
  const double scales[] = {1e-30, 1e-20, 1e-10, 1e-5, 1e5, 1e10, 1e13, 1e17, 1e20, 1e30};
  for (const double s : scales) {
    for (const double offset : {0.0, 1e3 * s}) {
      const Scene moved = scaled(base, s, offset);
      View given = base_view;
      given.camera.eye = base_view.camera.eye * s + offset;
      given.camera.target = base_view.camera.target * s + offset;
      given.camera.near *= s;
      given.camera.far *= s;
      const View views[] = {test::framed(moved, 160, 120), given};
      for (int k = 0; k < 2; ++k) {
        const View& v = views[k];
        char where[96];
        std::snprintf(where, sizeof where, "scale %g, offset %g, camera %s", s, offset,
                      k ? "given" : "framed");
        SCOPED_TRACE(where);
        const Frame ours = test::render_with(GetParam(), moved, v);
        const Frame rays = test::render_with("raycast", moved, v);
        const auto [either, same] = agreement(ours, rays);
        EXPECT_GE(double(same), 0.995 * double(either)) << same << " of " << either;
        const auto [either_base, same_base] = agreement(ours, base_ours);
        EXPECT_GE(double(same_base), 0.99 * double(either_base))
            << same_base << " of " << either_base;
      }
    }
  }
}

// Coordinates near FLT_MAX: every algorithm draws the ray caster's picture, or refuses.
TEST_P(Conventions, CoordinatesNearFloatMaxGiveOnePictureOrARefusal) {
  Scene base;
  test::add_mesh_object(base, test::box_mesh(glm::vec3(-1), glm::vec3(1)));
  test::add_mesh_object(base, test::box_mesh(glm::vec3(-0.2f), glm::vec3(1.5f)));
  for (const double s : {1e37, 1e38, 2e38}) {
    SCOPED_TRACE("scale " + std::to_string(s / 1e37) + "e37");
    const Scene moved = scaled(base, s, 0);
    View v = test::framed(base, 160, 120);
    v.camera.eye *= s, v.camera.target *= s;
    v.camera.near *= s, v.camera.far = std::min(v.camera.far * s, 3e38);
    const auto render = [&](const std::string& algo) -> std::optional<Frame> {
      try {
        return test::render_with(algo, moved, v);
      } catch (const Error&) {
        return std::nullopt;
      }
    };
    const std::optional<Frame> ours = render(GetParam()), rays = render("raycast");
    ASSERT_EQ(ours.has_value(), rays.has_value());
    if (!ours) continue;
    const auto [either, same] = agreement(*ours, *rays);
    EXPECT_GT(either, 1000u);
    EXPECT_GE(double(same), 0.995 * double(either));
  }
}

// Marking objects dynamic (Object::dynamic) never changes the picture. Algorithms that prepare the
// static environment once (the BSP tree) draw the dynamic objects apart, z-buffered into the same
// frame; where two objects meet, the two ways may round a pixel differently.
TEST_P(Conventions, DynamicObjectsGiveTheSamePicture) {
  const Scene base = test::small_default_scene();
  const View v = test::framed(base, 320, 240);
  const Frame all_static = test::render_with(GetParam(), base, v);
  for (const int every : {1, 2, 3}) {
    SCOPED_TRACE("every " + std::to_string(every) + " objects dynamic");
    Scene s = base;
    for (size_t o = 0; o < s.objects.size(); o += size_t(every)) s.objects[o].dynamic = true;
    const Frame f = test::render_with(GetParam(), s, v);
    const auto [either, same] = agreement(f, all_static);
    EXPECT_GT(either, 10000u);
    EXPECT_GE(double(same), 0.999 * double(either)) << same << " of " << either;
    size_t depth_off = 0;
    for (size_t p = 0; p < f.face.size(); ++p) {
      if (f.face[p] >= 0 && f.face[p] == all_static.face[p]) {
        depth_off += std::abs(f.depth[p] - all_static.depth[p]) > 1e-5f * all_static.depth[p];
      }
    }
    EXPECT_EQ(depth_off, 0u) << "a face's depth is its own, whichever pass drew it";
  }
}

// update() gives the frames a fresh build of the edited scene gives: after moving a dynamic
// object, moving a static one, making an object dynamic, and growing a dynamic object's mesh
// (which shifts the face ids of the objects after it).
TEST_P(Conventions, UpdateGivesTheFramesOfAFreshBuild) {
  Scene s = test::small_default_scene();
  s.objects[1].dynamic = true;
  const View v = test::framed(s, 240, 180);
  auto algo = make_algorithm(GetParam());
  algo->update(s);  // before any build: builds
  const Frame first = algo->render(v, {});
  EXPECT_EQ(first.face, test::render_with(GetParam(), s, v).face);
  const std::function<void(Scene&)> edits[] = {
      [](Scene& e) { e.objects[1].transform[3] += glm::vec4(0.4f, 0.1f, -0.3f, 0.0f); },
      [](Scene& e) { e.objects[2].transform[3] += glm::vec4(-0.2f, 0.0f, 0.2f, 0.0f); },
      [](Scene& e) { e.objects[3].dynamic = true; },
      [](Scene& e) {
        Mesh m = test::box_mesh(glm::vec3(-0.5f), glm::vec3(0.5f));
        m.add_face({0, 1, 2});  // one face more than the cube it replaces
        e.meshes.push_back(m);
        e.objects[1].mesh = uint32_t(e.meshes.size() - 1);
      },
  };
  for (size_t k = 0; k < std::size(edits); ++k) {
    SCOPED_TRACE("edit " + std::to_string(k));
    edits[k](s);
    algo->update(s);
    const Frame updated = algo->render(v, {});
    const Frame fresh = test::render_with(GetParam(), s, v);
    EXPECT_EQ(updated.face, fresh.face);
    EXPECT_EQ(updated.depth, fresh.depth);
  }
  EXPECT_NE(algo->render(v, {}).face, first.face) << "the edits moved something in the picture";
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : algorithms()) names.push_back(a.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(EveryAlgorithm, Conventions, testing::ValuesIn(algorithm_names()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace vsd
