// Vector output: the SVG of a frame's polygons in drawing order, coloured as the PNG.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_util.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace vsd {
namespace {

class Svg : public test::ScratchDirTest {};

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST_F(Svg, PolygonsInDrawingOrderOnePathPerRunOfAFace) {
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

TEST_F(Svg, AFaceIdOutsideTheSceneIsAnError) {
  Frame f(4, 4);
  const glm::dvec2 tri[] = {{0, 0}, {1, 0}, {0, 1}};
  const float d[] = {1, 1, 1};
  f.polygons.add(3, tri, d);
  FlatColors colors{{Rgba8{}}, Rgba8{}};
  EXPECT_THROW(write_svg((dir_ / "x.svg").string(), f, colors), Error);
  const float two[] = {1, 1};
  EXPECT_THROW(f.polygons.add(0, tri, two), Error);
}

}  // namespace
}  // namespace vsd
