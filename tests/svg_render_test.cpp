// The vector output of every algorithm that has one, drawn by a real SVG renderer (rsvg-convert,
// from Debian's librsvg2-bin): it must show the PNG's picture — cyclic overlaps and
// interpenetration included, and no seams along the splits — and each face's visible polygons
// must add up to the pixels it covers.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "png_util.hpp"
#include "test_util.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

std::vector<std::string> vector_algorithms() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : algorithms()) {
    if (a.capabilities.vector_output) names.push_back(a.name);
  }
  return names;
}

// The cycle and crossing quads, a colour per face.
Scene cycle_and_crossing() {
  Scene s = test::cycle_and_crossing_quads();
  for (int f = 0; f < 5; ++f) {
    const float t = 0.15f * float(f);
    Material colour;
    colour.base_color = {0.2f + t, 0.9f - t, 0.5f};
    s.materials.push_back(colour);
  }
  s.meshes[0].face_material = {1, 2, 3, 4, 5};
  return s;
}

class SvgRender : public test::ScratchDirTest, public testing::WithParamInterface<std::string> {
 protected:
  // The share of pixels where rsvg-convert's drawing of the SVG shows the PNG's colour.
  double svg_matches_png(const Scene& s, const View& v, size_t& paths, size_t& polygons) {
    RenderOptions o;
    o.vector_output = true;
    Frame f = test::render_with(GetParam(), s, v, o);
    polygons = f.polygons.size();
    shade(f, s, v, ShadeMode::kLambert);
    const std::string png = (dir_ / "f.png").string(), svg = (dir_ / "f.svg").string(),
                      drawn = (dir_ / "svg.png").string();
    write_png(png, f);
    write_svg(svg, f, flat_colors(s, v));
    std::ifstream in(svg);
    paths = 0;
    for (std::string line; std::getline(in, line);) paths += line.rfind("<path", 0) == 0;
    const std::string cmd = "rsvg-convert -b '#000' '" + svg + "' -o '" + drawn + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const test::Png a = test::read_png(png), b = test::read_png(drawn);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.color.size() != b.color.size() || a.color.empty()) return 0;
    size_t same = 0;
    for (size_t i = 0; i < a.color.size(); ++i) {
      const Rgba8 p = a.color[i], q = b.color[i];
      same += std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)}) <= 6;
    }
    return double(same) / double(a.color.size());
  }
};

TEST_P(SvgRender, ACycleAndCrossingPolygonsDrawnAsThePng) {
  const Scene s = cycle_and_crossing();
  const View v = test::cycle_and_crossing_view(640, 640);
  size_t paths = 0, polygons = 0;
  const double match = svg_matches_png(s, v, paths, polygons);
  std::printf(
      "[ svg ] %-10s cycle: %.3f%% of pixels as the PNG, %zu polygons in %zu paths for "
      "5 faces\n",
      GetParam().c_str(), 100 * match, polygons, paths);
  EXPECT_GE(match, 0.98);
  EXPECT_GT(polygons, 5u) << "a cycle and a crossing cannot be drawn without splitting";
  EXPECT_LE(paths, polygons);
}

// Two boxes through each other and a sheet through both: every visible edge where they meet is an
// intersection line the algorithm must cut along.
TEST_P(SvgRender, InterpenetratingBoxesDrawnAsThePng) {
  Scene s;
  const glm::mat4 tilt = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0.3f, 0.2f)),
                                     glm::radians(35.0f), glm::vec3(0.3f, 1.0f, 0.2f));
  test::add_mesh_object(s, test::box_mesh());
  test::add_mesh_object(s, test::box_mesh(), tilt);
  Mesh sheet;
  sheet.positions = {{-2.5f, -0.2f, -2}, {2.5f, 0.4f, -2}, {2.5f, 0.4f, 2}, {-2.5f, -0.2f, 2}};
  sheet.add_face({0, 1, 2, 3});
  sheet.add_face({0, 3, 2, 1});
  test::add_mesh_object(s, sheet);
  for (int f = 0; f < 14; ++f) {
    Material m;  // a colour per face, so that every cut shows
    m.base_color = {float(f % 3) * 0.4f + 0.1f, float((f / 3) % 3) * 0.4f + 0.1f, 0.6f};
    s.materials.push_back(m);
  }
  for (Mesh& m : s.meshes) m.face_material.clear();
  for (size_t o = 0; o < s.objects.size(); ++o) {
    Mesh& m = s.meshes[s.objects[o].mesh];
    for (size_t f = 0; f < m.face_count(); ++f) m.face_material.push_back(uint32_t(1 + 6 * o + f));
  }
  const View v = test::framed(s, 640, 480);
  size_t paths = 0, polygons = 0;
  const double match = svg_matches_png(s, v, paths, polygons);
  std::printf(
      "[ svg ] %-10s interpenetration: %.3f%% of pixels as the PNG, %zu polygons in %zu "
      "paths for %zu faces\n",
      GetParam().c_str(), 100 * match, polygons, paths, s.face_count());
  EXPECT_GE(match, 0.98);
  EXPECT_GT(polygons, s.face_count()) << "interpenetration cannot be drawn without splitting";
}

TEST_P(SvgRender, VisiblePolygonsAddUpToTheCoveredPixels) {
  const Scene s = default_scene();
  const View v = test::framed(s, 480, 360);
  RenderOptions o;
  o.vector_output = true;
  const Frame f = test::render_with(GetParam(), s, v, o);
  const std::string path = (dir_ / "v.json").string();
  write_visible_polygons_json(path, f);
  const auto j = nlohmann::json::parse(std::ifstream(path));
  double visible = 0;
  std::map<int, double> by_face;
  for (const auto& face : j["faces"]) {
    visible += face["visible_area"].get<double>();
    EXPECT_LE(face["visible_share"].get<double>(), 1.0 + 1e-9);
    by_face[face["face"].get<int>()] = face["visible_area"].get<double>();
  }
  const double covered = f.stats.get("pixels_covered");
  EXPECT_NEAR(visible, covered, 0.01 * covered);
  // Per face, within the pixels along its outline.
  std::map<int, double> pixels;
  for (const int32_t id : f.face) {
    if (id >= 0) pixels[id] += 1;
  }
  for (const auto& [id, n] : pixels) {
    if (n > 2000) {
      EXPECT_NEAR(by_face[id], n, 0.05 * n) << "face " << id;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryVectorAlgorithm, SvgRender, testing::ValuesIn(vector_algorithms()),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace vsd
