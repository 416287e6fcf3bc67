// Depth sort: each of Newell's tests deciding on a pair built for it, reordering, cycles and
// piercings split, the near plane, coplanar neighbours and real meshes against the ray caster,
// thread independence, the explain trace and the command line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "oracles/compare.hpp"
#include "oracles/oracle_views.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

constexpr double kMinAgreement = 0.999;

Frame depthsort(const Scene& s, const View& v, const RenderOptions& o = {}) {
  return test::render_with("depthsort", s, v, o);
}

// Depth sort's frame against the ray caster's: at least 99.9% of the covered pixels the same face,
// the same depth (1e-3 relative) wherever the face is the same, and something covered.
Frame expect_agrees_with_raycast(const std::string& name, const Scene& s, const View& v,
                                 CullMode cull = CullMode::kNone) {
  SCOPED_TRACE(name);
  RenderOptions o;
  o.cull = cull;
  const Frame ours = depthsort(s, v, o);
  const Frame rays = test::render_with("raycast", s, v, o);
  const Agreement a = compare(ours, rays, 1e-3);
  std::printf("[ depthsort ] %-32s %9.5f%% of %zu covered pixels, %zu depth misses\n", name.c_str(),
              100 * a.fraction, a.covered, a.depth_bad);
  EXPECT_GE(a.fraction, kMinAgreement);
  EXPECT_EQ(a.depth_bad, 0u);
  EXPECT_GT(a.covered, size_t(v.width) * v.height / 50) << "the view must show something";
  EXPECT_EQ(ours.stats.get("order_fallbacks"), 0.0);
  return ours;
}

// A quad of four corners given in pixel coordinates (x right, y down) and z.
void quad(test::MeshBuilder& b, glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3) {
  b.face({b.vertex(p0.x, p0.y, p0.z), b.vertex(p1.x, p1.y, p1.z), b.vertex(p2.x, p2.y, p2.z),
          b.vertex(p3.x, p3.y, p3.z)});
}

// An axis-aligned square [x0, x1] x [y0, y1] (pixels) whose z runs linearly from z_left at x0 to
// z_right at x1 (the eye of pixel_view looks down -z from z = 10).
void tilted_square(test::MeshBuilder& b, double x0, double y0, double x1, double y1, double z_left,
                   double z_right) {
  quad(b, {x0, y0, z_left}, {x0, y1, z_left}, {x1, y1, z_right}, {x1, y0, z_right});
}

Scene scene_of(const test::MeshBuilder& b) {
  Scene s;
  test::add_mesh_object(s, b.mesh);
  return s;
}

const char* const kDecided[] = {"decided_x_extent",
                                "decided_y_extent",
                                "decided_p_behind_q",
                                "decided_q_in_front_of_p",
                                "decided_projections_disjoint",
                                "decided_screen_grid"};

// One pair whose depth ranges overlap: exactly the named test decides it, nothing moves or splits,
// and the picture is the ray caster's.
void expect_decided_by(const std::string& name, const Scene& s) {
  SCOPED_TRACE(name);
  const View v = test::pixel_view(24, 24);
  const Frame f = depthsort(s, v);
  EXPECT_EQ(f.stats.get("fragments_in"), 2.0);
  EXPECT_EQ(f.stats.get("depth_overlaps"), 1.0);
  for (const char* counter : kDecided) {
    EXPECT_EQ(f.stats.get(counter), counter == name ? 1.0 : 0.0) << counter;
  }
  EXPECT_EQ(f.stats.get("reorders"), 0.0);
  EXPECT_EQ(f.stats.get("splits"), 0.0);
  const Frame rays = test::render_with("raycast", s, v);
  EXPECT_EQ(f.face, rays.face);
}

TEST(DepthSort, EachNewellTestDecidesThePairBuiltForIt) {
  // Both squares tilt from z = -1 to +1, so their depth ranges overlap.
  {
    test::MeshBuilder b;  // side by side in x, touching at x = 10
    tilted_square(b, 2, 4, 10, 20, -1, 1);
    tilted_square(b, 10, 4, 18, 20, 1, -1);
    expect_decided_by("decided_x_extent", scene_of(b));
  }
  {
    test::MeshBuilder b;  // one above the other in y, touching at y = 10
    tilted_square(b, 4, 2, 20, 10, -1, 1);
    tilted_square(b, 4, 10, 20, 18, 1, -1);
    expect_decided_by("decided_y_extent", scene_of(b));
  }
  {
    test::MeshBuilder b;  // parallel, overlapping on screen: the far one behind the near's plane
    tilted_square(b, 2, 2, 18, 16, -1, 1);  // z = -1 + (x - 2) / 8
    tilted_square(b, 6, 6, 22, 22, 0, 2);   // the same plane raised by 0.5
    expect_decided_by("decided_p_behind_q", scene_of(b));
  }
  {
    // P, the far one, reaches in front of Q's plane (Q rises steeply), but Q lies wholly in front
    // of P's plane.
    test::MeshBuilder b;
    tilted_square(b, 0, 2, 22, 20, -1.2, 1.0);  // z = -1.2 + 0.1 x
    tilted_square(b, 4, 6, 8, 14, -0.3, 0.9);   // above P's z of -0.8 .. -0.4 there
    expect_decided_by("decided_q_in_front_of_p", scene_of(b));
  }
  {
    // Two triangles whose boxes overlap but whose projections do not, each crossing the other's
    // plane (an X seen from the side).
    test::MeshBuilder b;
    // (Their edges miss every pixel centre, so coverage does not hang on the fill rule.)
    b.face({b.vertex(0, 0, -1), b.vertex(0, 10.3, -1), b.vertex(10.3, 0, 1)});
    b.face({b.vertex(12.3, 2, -1.4), b.vertex(2, 12.3, 0.6), b.vertex(12.3, 12.3, -1.4)});
    expect_decided_by("decided_projections_disjoint", scene_of(b));
  }
}

TEST(DepthSort, AFarCornerDoesNotPutAFaceBehindWhatItHides) {
  // P reaches farthest (its right edge at z = -3) but where it overlaps Q it is in front; Q, flat
  // at z = -1, lies wholly behind P's plane: Q must be drawn first.
  test::MeshBuilder b;
  tilted_square(b, 2, 2, 22, 22, 1, -3);
  tilted_square(b, 0, 6, 8, 16, -1, -1);
  const Scene s = scene_of(b);
  const Frame f = expect_agrees_with_raycast("reordered pair", s, test::pixel_view(24, 24));
  EXPECT_EQ(f.stats.get("reorders"), 1.0);
  EXPECT_EQ(f.stats.get("splits"), 0.0);
  EXPECT_EQ(f.face[f.pixel(4, 10)], 0);  // P over Q
}

// A close-up perspective view of the scene's quads.
View close_up(glm::dvec3 eye = {0.2, 0.1, 8}, glm::dvec3 target = {0, -0.5, 0}) {
  View v;
  v.width = v.height = 400;
  v.camera.eye = eye;
  v.camera.target = target;
  v.camera.fovy = 50;
  v.camera.near = 1;
  v.camera.far = 20;
  return v;
}

Scene scene_of_mesh(Mesh m) {
  Scene s;
  test::add_mesh_object(s, std::move(m));
  return s;
}

void add_quad(Mesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
  const uint32_t i = uint32_t(m.positions.size());
  m.positions.insert(m.positions.end(), {a, b, c, d});
  m.add_face({i, i + 1, i + 2, i + 3});
}

TEST(DepthSort, ThreeQuadsOverlappingCyclicallyAreSplit) {
  // Three long quads, each over the next and under the previous: no depth order exists. Each
  // reaches across the others' planes, so the loop finds the cycle as pairs that fail every test
  // and the reversed ones, and splits them.
  Mesh m;
  for (int k = 0; k < 3; ++k) {
    const glm::mat4 r =
        glm::rotate(glm::mat4(1.0f), glm::radians(120.0f * float(k)), glm::vec3(0, 0, 1));
    auto p = [&](float x, float y, float z) { return glm::vec3(r * glm::vec4(x, y, z, 1.0f)); };
    add_quad(m, p(-2, 0.4f, 0.3f), p(2, 0.4f, -0.3f), p(2, 0.9f, -0.3f), p(-2, 0.9f, 0.3f));
  }
  const Frame f = expect_agrees_with_raycast("cyclic overlap", scene_of_mesh(m), close_up());
  EXPECT_GT(f.stats.get("splits"), 0.0);
  EXPECT_GT(f.stats.get("fragments_out"), 3.0);
}

TEST(DepthSort, ThreeSticksInACycleAreSplit) {
  // Three thin boxes on a ring, each rising along its length over the next (the default scene's
  // sticks): their faces reach across each other's planes, so the cycle is cut as piercings.
  Scene s;
  for (int i = 0; i < 3; ++i) {
    const float phi = glm::radians(120.0f * float(i));
    glm::mat4 m = glm::translate(glm::mat4(1.0f),
                                 glm::vec3(0.55f * std::cos(phi), 0.0f, 0.55f * std::sin(phi)));
    m = glm::rotate(m, -phi, glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(12.0f), glm::vec3(1, 0, 0));
    test::add_mesh_object(s, test::box_mesh(), glm::scale(m, glm::vec3(0.16f, 0.06f, 1.5f)));
  }
  const View v = framed(s, 400, 400);
  const Frame f = expect_agrees_with_raycast("three sticks", s, v);
  EXPECT_GT(f.stats.get("splits"), 0.0);
  expect_agrees_with_raycast("three sticks culled", s, v, CullMode::kBack);
}

TEST(DepthSort, InterpenetratingQuadsAreSplitAlongTheirIntersection) {
  Mesh m;  // an X: two quads crossing along x = 0
  add_quad(m, {-3, -2, -1}, {3, -2, 1}, {3, 2, 1}, {-3, 2, -1});
  add_quad(m, {-3, -2, 1}, {3, -2, -1}, {3, 2, -1}, {-3, 2, 1});
  const Frame f = expect_agrees_with_raycast("X", scene_of_mesh(m), close_up({0.5, 0.3, 8}, {}));
  EXPECT_GT(f.stats.get("splits"), 0.0);
  EXPECT_EQ(f.stats.get("cycles"), 0.0);
}

TEST(DepthSort, APolygonPiercedByAnotherIsSplit) {
  Mesh m;  // a sheet facing the eye, and a narrow quad through its middle, tilted towards the eye
  add_quad(m, {-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0});
  add_quad(m, {-0.4f, -0.3f, -2}, {0.4f, -0.3f, -2}, {0.4f, 0.5f, 2}, {-0.4f, 0.5f, 2});
  const Frame f =
      expect_agrees_with_raycast("pierced", scene_of_mesh(m), close_up({0.3, -2.5, 7}, {}));
  EXPECT_GT(f.stats.get("splits"), 0.0);
}

TEST(DepthSort, CoplanarNeighboursAreNotSplit) {
  // A 4 x 4 tiling of a tilted plane (shared edges), with a square floating over it.
  Mesh m;
  auto z = [](float x, float y) { return 0.2f * x - 0.1f * y; };
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const float x0 = float(i) - 2, y0 = float(j) - 2, x1 = x0 + 1, y1 = y0 + 1;
      add_quad(m, {x0, y0, z(x0, y0)}, {x1, y0, z(x1, y0)}, {x1, y1, z(x1, y1)},
               {x0, y1, z(x0, y1)});
    }
  }
  add_quad(m, {-1, -1, 1}, {1.5f, -1, 1}, {1.5f, 1.5f, 1.2f}, {-1, 1.5f, 1.2f});
  const Frame f =
      expect_agrees_with_raycast("coplanar tiles", scene_of_mesh(m), close_up({1, 2, 8}, {}));
  EXPECT_EQ(f.stats.get("splits"), 0.0);
  EXPECT_EQ(f.stats.get("fragments_out"), 17.0);
}

TEST(DepthSort, APolygonCrossingTheNearPlaneShowsItsVisiblePart) {
  // A ground square reaching behind the eye, and a box standing on it.
  Scene s;
  Mesh ground;
  add_quad(ground, {-10, 0, 10}, {10, 0, 10}, {10, 0, -10}, {-10, 0, -10});
  test::add_mesh_object(s, ground);
  test::add_mesh_object(s, test::box_mesh({-1, 0, -2}, {1, 1.5f, 0}));
  View v;
  v.width = 480;
  v.height = 320;
  v.camera.eye = {0.5, 0.6, 4};
  v.camera.target = {0, 0.5, -1};
  v.camera.fovy = 70;
  v.camera.near = 0.05;
  v.camera.far = 40;
  const Frame f = expect_agrees_with_raycast("near plane", s, v);
  EXPECT_EQ(f.stats.get("fragments_outside"), 0.0);
  EXPECT_GT(f.stats.get("depth_overlaps"), 0.0);
  expect_agrees_with_raycast("near plane culled", s, v, CullMode::kBack);
}

TEST(DepthSort, DefaultSceneWithItsCycleAndInterpenetration) {
  const Scene s = default_scene();
  const Frame f = expect_agrees_with_raycast("default scene", s, framed(s, 800, 600));
  EXPECT_GT(f.stats.get("cycles"), 0.0);
  EXPECT_GT(f.stats.get("splits"), 0.0);
}

class DepthSortMeshes : public testing::TestWithParam<const char*> {};

TEST_P(DepthSortMeshes, AgreeWithRaycastPerspectiveOrthographicCulled) {
  const Scene s = load_scene(mesh_path(GetParam()));
  View v = framed(s, 1600, 1200);
  const std::string name = GetParam();
  expect_agrees_with_raycast(name, s, v);
  expect_agrees_with_raycast(name + " culled", s, v, CullMode::kBack);
  v.camera.projection = Projection::kOrthographic;
  expect_agrees_with_raycast(name + " ortho", s, v);
  expect_agrees_with_raycast(name + " ortho culled", s, v, CullMode::kBack);
}

INSTANTIATE_TEST_SUITE_P(Cgal, DepthSortMeshes, testing::Values("armadillo.off", "bunny00.off"));

Stats without_time(Stats s) {
  Stats out;
  for (const auto& [name, value] : s.entries()) {
    if (name != "sort_ms") out.set(name, value);
  }
  return out;
}

TEST(DepthSort, FrameIsIdenticalForEveryThreadCount) {
  const Scene s = default_scene();
  const View v = framed(s, 640, 480);
  auto a = make_algorithm("depthsort");
  a->build(s);
  RenderOptions o;
  o.threads = 1;
  o.vector_output = true;
  const Frame one = a->render(v, o);
  o.threads = 2;
  const Frame two = a->render(v, o);
  EXPECT_EQ(one.face, two.face);
  EXPECT_EQ(std::memcmp(one.depth.data(), two.depth.data(), one.depth.size() * sizeof(float)), 0);
  EXPECT_EQ(without_time(one.stats).entries(), without_time(two.stats).entries());
  EXPECT_EQ(one.polygons.face, two.polygons.face);
  EXPECT_EQ(one.polygons.points, two.polygons.points);
}

TEST(DepthSort, VectorOutputListsTheDrawingOrder) {
  test::MeshBuilder b;
  tilted_square(b, 2, 2, 22, 22, 1, -3);
  tilted_square(b, 0, 6, 8, 16, -1, -1);
  RenderOptions o;
  o.vector_output = true;
  const Frame f = depthsort(scene_of(b), test::pixel_view(24, 24), o);
  ASSERT_EQ(f.polygons.size(), 2u);
  EXPECT_EQ(f.polygons.face, (std::vector<int32_t>{1, 0}));  // Q first, then P over it
}

TEST(DepthSort, ExplainWritesTheTraceAndTheDrawingOrder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("vsd_depthsort_explain_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  Mesh m;
  add_quad(m, {-3, -2, -1}, {3, -2, 1}, {3, 2, 1}, {-3, 2, -1});
  add_quad(m, {-3, -2, 1}, {3, -2, -1}, {3, 2, -1}, {-3, 2, 1});
  RenderOptions o;
  o.explain_dir = dir.string();
  depthsort(scene_of_mesh(m), close_up({0.5, 0.3, 8}, {}), o);
  std::ifstream in(dir / "depthsort_trace.txt");
  std::stringstream text;
  text << in.rdbuf();
  test::expect_contains(text.str(), "fragments in");
  test::expect_contains(text.str(), "split: fragment");
  test::expect_contains(text.str(), "piece of");
  EXPECT_TRUE(std::filesystem::exists(dir / "drawing_order.png"));
  std::filesystem::remove_all(dir);
}

TEST(DepthSort, CommandLineWritesAnSvgOfTheDefaultScene) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vsd_depthsort_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string svg = (dir / "out.svg").string();
  const std::string cmd = "'" VSD_CLI "' render --algo depthsort --width 320 --height 240 --svg '" +
                          svg + "' --out '" + (dir / "out.png").string() + "' >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::ifstream in(svg);
  std::stringstream text;
  text << in.rdbuf();
  test::expect_contains(text.str(), "<svg");
  test::expect_contains(text.str(), "<path");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vsd
