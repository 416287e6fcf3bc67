// Vector output: the SVG of a frame's polygons in drawing order, coloured as the PNG, and each
// face's visible region.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

class VectorOutput : public test::ScratchDirTest {};

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST_F(VectorOutput, PolygonsInDrawingOrderOnePathPerRunOfAFace) {
  Scene s;
  test::MeshBuilder b;
  b.face({b.vertex(1, 1), b.vertex(1, 9), b.vertex(9, 9)});
  b.face({b.vertex(2, 2), b.vertex(2, 8), b.vertex(8, 8), b.vertex(8, 2)});
  s.materials.push_back({"red", {1, 0, 0}});
  b.mesh.face_material = {0, 1};
  test::add_mesh_object(s, b.mesh);
  const View v = test::pixel_view(10, 10);
  Frame f(10, 10);
  const glm::dvec2 tri[] = {{1, 1}, {1, 9}, {9, 9}}, left[] = {{2, 2}, {2, 8}, {5, 8}},
                   right[] = {{5, 8}, {8, 8}, {8, 2}, {2, 2}};
  const float d3[] = {5, 5, 5}, d4[] = {5, 5, 5, 5};
  f.polygons.add(0, tri, d3);
  f.polygons.add(1, left, d3);  // face 1 split in two fragments, drawn one after the other
  f.polygons.add(1, right, d4);
  f.polygons.add(0, tri, d3);  // face 0 again, over both
  const FlatColors colors = flat_colors(s, v);
  const std::string path = (dir_ / "x.svg").string();
  write_svg(path, f, colors);
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  const std::string svg = text.str();
  EXPECT_EQ(count(svg, "<path"), 3u);
  EXPECT_EQ(count(svg, "data-face=\"1\""), 1u);
  EXPECT_EQ(count(svg, "data-face=\"0\""), 2u);
  EXPECT_NE(svg.find("d=\"M2 2 L2 8 L5 8 Z M5 8 L8 8 L8 2 L2 2 Z\""), std::string::npos) << svg;
  EXPECT_LT(svg.find("data-face=\"1\""), svg.rfind("data-face=\"0\"")) << "drawing order kept";
  EXPECT_NE(svg.find("viewBox=\"0 0 10 10\""), std::string::npos);
  // The colours are the PNG's: shading a pixel of each face gives the same one.
  Frame shaded = test::render_with("zbuffer", s, v);
  shade(shaded, s, v, ShadeMode::kLambert);
  const Rgba8 red = shaded.color[shaded.pixel(5, 5)];
  char hex[8];
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", red.r, red.g, red.b);
  EXPECT_EQ(colors.face[1].r, red.r);
  EXPECT_NE(svg.find(std::string("fill=\"") + hex + "\" stroke"), std::string::npos);
}

TEST_F(VectorOutput, AFaceIdOutsideTheSceneIsAnError) {
  Frame f(4, 4);
  const glm::dvec2 tri[] = {{0, 0}, {1, 0}, {0, 1}};
  const float d[] = {1, 1, 1};
  f.polygons.add(3, tri, d);
  FlatColors colors{{Rgba8{}}, Rgba8{}};
  EXPECT_THROW(write_svg((dir_ / "x.svg").string(), f, colors), Error);
  const float two[] = {1, 1};
  EXPECT_THROW(f.polygons.add(0, tri, two), Error);
}

// Two squares, the second drawn over a quarter of the first: the first shows three quarters.
TEST_F(VectorOutput, VisiblePolygonsAreWhatLaterPolygonsLeave) {
  Frame f(20, 20);
  const glm::dvec2 a[] = {{0, 0}, {0, 10}, {10, 10}, {10, 0}},
                   b[] = {{5, 5}, {5, 15}, {15, 15}, {15, 5}};
  const float d[] = {1, 1, 1, 1};
  f.polygons.add(4, a, d);
  f.polygons.add(2, b, d);
  const std::string path = (dir_ / "v.json").string();
  write_visible_polygons_json(path, f);
  const auto j = nlohmann::json::parse(std::ifstream(path));
  ASSERT_EQ(j["faces"].size(), 2u);
  EXPECT_EQ(j["faces"][0]["face"], 2);  // by face id
  EXPECT_DOUBLE_EQ(j["faces"][0]["visible_share"].get<double>(), 1.0);
  const auto& first = j["faces"][1];
  EXPECT_EQ(first["face"], 4);
  EXPECT_DOUBLE_EQ(first["projected_area"].get<double>(), 100.0);
  EXPECT_NEAR(first["visible_area"].get<double>(), 75.0, 1e-9);
  EXPECT_NEAR(first["visible_share"].get<double>(), 0.75, 1e-12);
  double area = 0;
  for (const auto& poly : first["polygons"]) {
    const size_t n = poly.size();
    for (size_t k = 0; k < n; ++k) {
      area += 0.5 * (poly[k][0].get<double>() * poly[(k + 1) % n][1].get<double>() -
                     poly[(k + 1) % n][0].get<double>() * poly[k][1].get<double>());
    }
  }
  EXPECT_NEAR(std::fabs(area), 75.0, 1e-9) << "the pieces are disjoint and cover what shows";
}

}  // namespace
}  // namespace vsd
