// Warnock's area subdivision: its rules, Blinn's triage bookkeeping, sub-pixel polygons and the
// explain picture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

double stat_sum(const Frame& f, const std::string& prefix) {
  double sum = 0;
  for (const auto& [k, v] : f.stats.entries()) {
    if (k.rfind(prefix, 0) == 0) sum += v;
  }
  return sum;
}

// The statistics add up: areas per level to the areas visited, and every area is either decided
// by a rule or cut in four (or two, where it is one pixel wide or high).
TEST(Warnock, AreasAndRulesAddUp) {
  const Scene s = test::small_default_scene();
  const Frame f = test::render_with("warnock", s, test::framed(s, 320, 240));
  EXPECT_EQ(stat_sum(f, "areas_level_"), f.stats.get("areas"));
  const double decided = stat_sum(f, "decided_");
  EXPECT_GT(decided, 0.0);
  EXPECT_LT(decided, f.stats.get("areas"));
  for (const char* rule :
       {"decided_empty", "decided_one_polygon", "decided_front_surrounder", "decided_pixel"}) {
    EXPECT_GT(f.stats.get(rule), 0.0) << rule;
  }
  EXPECT_GE(test::face_agreement(f, test::render_with("raycast", s, test::framed(s, 320, 240))),
            0.999);
}

// Blinn's triage: only the parent's intersectors are classified again, so the classifications
// are far fewer than polygons times areas.
TEST(Warnock, OnlyIntersectorsAreReclassified) {
  const Scene s = default_scene();
  const Frame f = test::render_with("warnock", s, test::framed(s, 480, 360));
  const double all = f.stats.get("polygons_projected") * f.stats.get("areas");
  EXPECT_GT(f.stats.get("polygons_reclassified"), f.stats.get("polygons_projected"));
  EXPECT_LT(f.stats.get("polygons_reclassified"), 0.01 * all);
}

// A few large polygons: a wall surrounding the whole view and two quads in front of it. Most of
// the picture is decided in big areas, by far fewer areas than pixels.
TEST(Warnock, LargePolygonsAreDecidedInLargeAreas) {
  test::MeshBuilder b;
  b.face({b.vertex(-50, -50, -5), b.vertex(-50, 400, -5), b.vertex(500, 400, -5),
          b.vertex(500, -50, -5)});
  b.face(
      {b.vertex(40, 30, -1), b.vertex(40, 200, -1), b.vertex(250, 200, -1), b.vertex(250, 30, -1)});
  b.face({b.vertex(150, 100, -3), b.vertex(150, 280, 0), b.vertex(380, 280, 0),
          b.vertex(380, 100, -3)});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const View v = test::pixel_view(400, 300);
  const Frame f = test::render_with("warnock", s, v);
  EXPECT_EQ(f.face, test::render_with("zbuffer", s, v).face);
  EXPECT_LT(f.stats.get("areas"), 0.1 * 400 * 300);
  EXPECT_GT(f.stats.get("decided_one_surrounder") + f.stats.get("decided_front_surrounder"), 10.0);
  EXPECT_EQ(f.stats.get("pixels_covered"), 400.0 * 300.0) << "the wall surrounds the view";
}

// Triangles smaller than a pixel cover exactly the pixel centres the fill rule gives them: the
// same as the z-buffer's, corners snapped alike.
TEST(Warnock, SubPixelPolygonsCoverWhatTheFillRuleSays) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 64), small(-0.4, 0.4);
  test::MeshBuilder b;
  for (int i = 0; i < 3000; ++i) {
    const double x = u(rng), y = u(rng), z = -1 - 0.001 * i;
    b.face({b.vertex(x, y, z), b.vertex(x + small(rng), y + small(rng), z),
            b.vertex(x + small(rng), y + small(rng), z)});
  }
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const View v = test::pixel_view(64, 64);
  const Frame w = test::render_with("warnock", s, v), z = test::render_with("zbuffer", s, v);
  EXPECT_EQ(w.face, z.face);
  EXPECT_GT(w.stats.get("pixels_covered"), 50.0);
}

// Sub-pixel subdivision: 4 x 4 samples a pixel give the colour of a 16-sample supersampled ray
// cast within a mean absolute error of 2/255 a channel; face ids stay the pixel centres'. Two
// boxes that cast no shadow on each other (the ray caster's colour has shadows, flat shading
// none), tilted so their edges cross pixels at every angle.
TEST(Warnock, SubPixelSamplesMatchASupersampledRayCast) {
  Scene s;
  s.materials.push_back({"red", {0.9f, 0.2f, 0.1f}});
  Mesh box = test::box_mesh(glm::vec3(-1), glm::vec3(1));
  glm::mat4 t = glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0.3f, 1, 0.2f));
  test::add_mesh_object(s, box, glm::translate(glm::mat4(1.0f), glm::vec3(-1.5f, 0, 0)) * t);
  test::add_mesh_object(s, box,
                        glm::translate(glm::mat4(1.0f), glm::vec3(1.6f, 0.3f, -0.5f)) *
                            glm::rotate(t, 0.9f, glm::vec3(1, 0, 0)));
  s.objects[1].material = 1;
  const View v = test::framed(s, 160, 120);
  RenderOptions o;
  o.samples = 4;
  const Frame w = test::render_with("warnock", s, v, o);
  const Frame r = test::render_with("raycast", s, v, o);
  ASSERT_EQ(w.color.size(), r.color.size());
  double error = 0;
  size_t edge_pixels = 0;
  for (size_t i = 0; i < w.color.size(); ++i) {
    const Rgba8 a = w.color[i], b = r.color[i];
    error += std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
    edge_pixels += i > 0 && w.face[i] != w.face[i - 1];
  }
  std::printf("[ measure ] mean absolute error %.3f of 255\n",
              error / (3.0 * double(w.color.size())));
  EXPECT_LE(error / (3.0 * double(w.color.size())), 2.0) << "mean absolute error, of 255";
  EXPECT_GT(edge_pixels, 100u) << "the picture has edges to smooth";
  EXPECT_EQ(w.face, test::render_with("warnock", s, v).face) << "ids are the pixel centres'";
  EXPECT_EQ(w.stats.get("subpixel_samples"), 160.0 * 120.0 * 16.0);
}

class WarnockExplain : public test::ScratchDirTest {};

TEST_F(WarnockExplain, TheQuadtreeColouredByRule) {
  const Scene s = test::small_default_scene();
  RenderOptions o;
  o.explain_dir = dir_.string();
  test::render_with("warnock", s, test::framed(s, 320, 240), o);
  EXPECT_GT(std::filesystem::file_size(dir_ / "warnock_quadtree.png"), 1000u);
}

}  // namespace
}  // namespace vsd
