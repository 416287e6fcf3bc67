// The top-left fill rule: faces sharing edges cover every pixel centre exactly once, including
// centres lying exactly on shared edges and vertices.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"

namespace vsd {
namespace {

// Renders a mesh and returns how many fragments each pixel tested (the z-buffer's overdraw counts
// come back through fragments_tested; depth complexity 1 everywhere means exactly once).
Frame render(const Scene& scene, const View& view) {
  auto zb = make_algorithm("zbuffer");
  zb->build(scene);
  RenderOptions o;
  o.pixel_counts = true;
  return zb->render(view, o);
}

TEST(FillRule, TessellatedQuadCoversEveryPixelOnce) {
  const int w = 37, h = 23, nx = 6, ny = 5;
  test::MeshBuilder b;
  // Grid vertices: interior ones on pixel centres, edges and odd sub-pixel spots.
  std::vector<uint32_t> id((nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      double x = double(i) * w / nx, y = double(j) * h / ny;
      if (i > 0 && i < nx)
        x = std::floor(x) + ((i + j) % 3 == 0 ? 0.5 : ((i + j) % 3 == 1 ? 0.0 : 0.25));
      if (j > 0 && j < ny) y = std::floor(y) + (i % 2 ? 0.5 : 0.0);
      id[j * (nx + 1) + i] = b.vertex(x, y);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = id[j * (nx + 1) + i], c = id[j * (nx + 1) + i + 1];
      const uint32_t d = id[(j + 1) * (nx + 1) + i], e = id[(j + 1) * (nx + 1) + i + 1];
      if ((i + j) % 2) {
        b.face({a, d, e});
        b.face({a, e, c});
      } else {
        b.face({a, d, c});
        b.face({c, e, d});  // the other winding: the rule must not depend on it
      }
    }
  }
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const Frame f = render(s, test::pixel_view(w, h));
  EXPECT_EQ(f.stats.get("fragments_tested"), double(w * h));
  EXPECT_EQ(f.stats.get("depth_complexity_max"), 1.0);
  for (int32_t face : f.face) ASSERT_GE(face, 0);
}

TEST(FillRule, TriangleFanCoversEveryPixelOnce) {
  const int w = 40, h = 30;
  test::MeshBuilder b;
  const uint32_t centre = b.vertex(20.5, 15.5);  // on a pixel centre: every spoke passes through it
  // Rim vertices around the image border, corners included, some spokes at 45 degrees.
  const double rim[][2] = {{0, 0},    {5.5, 0},   {20.5, 0}, {35.5, 0},  {40, 0},
                           {40, 0.5}, {40, 15.5}, {40, 30},  {25.5, 30}, {20.5, 30},
                           {5.5, 30}, {0, 30},    {0, 15.5}, {0, 1.5}};
  std::vector<uint32_t> r;
  for (const auto& p : rim) r.push_back(b.vertex(p[0], p[1]));
  for (size_t i = 0; i < r.size(); ++i) b.face({centre, r[i], r[(i + 1) % r.size()]});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const Frame f = render(s, test::pixel_view(w, h));
  EXPECT_EQ(f.stats.get("fragments_tested"), double(w * h));
  EXPECT_EQ(f.stats.get("depth_complexity_max"), 1.0);
}

TEST(FillRule, CentreOnEdgeFollowsTopLeft) {
  // A square exactly covering pixels [2, 6) x [3, 7) by its centres on the edges x = 2.5 etc.:
  // left and top edges through centres are in, right and bottom ones are out.
  test::MeshBuilder b;
  const uint32_t a = b.vertex(2.5, 3.5), c = b.vertex(6.5, 3.5), d = b.vertex(6.5, 7.5),
                 e = b.vertex(2.5, 7.5);
  b.face({a, e, d, c});
  Scene s;
  test::add_mesh_object(s, b.mesh);
  const Frame f = render(s, test::pixel_view(10, 10));
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      const bool in = x >= 2 && x < 6 && y >= 3 && y < 7;
      EXPECT_EQ(f.face[f.pixel(x, y)], in ? 0 : -1) << "pixel " << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace vsd
