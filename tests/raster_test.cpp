// The rasteriser's triangle setup: plane equations of window z.
#include <gtest/gtest.h>

#include <cmath>

#include "raster/triangle_setup.hpp"
#include "test_util.hpp"

namespace vsd {
namespace {

// Window z interpolated over a triangle far from the image origin is as precise as near it: the
// plane is anchored at the triangle, so its error does not grow with the distance from pixel (0,
// 0).
TEST(TriangleSetup, DepthPlaneIsAnchoredAtTheTriangle) {
  const View v = test::pixel_view(32768, 8);
  const glm::dmat4 mvp =
      projection_matrix(v.camera, double(v.width) / v.height) * view_matrix(v.camera);
  const Viewport vp(v);
  // A steep triangle three pixels wide near x = 30000: window z runs from ~0 to ~0.8.
  const glm::dvec3 world[3] = {{30000.3, -1.2, 8.9}, {30003.1, -6.7, -70.0}, {30001.7, -7.4, 2.0}};
  glm::dvec4 clip[3];
  long double sx[3], sy[3], sz[3];
  for (int i = 0; i < 3; ++i) {
    clip[i] = mvp * glm::dvec4(world[i], 1.0);
    // The snapped screen vertex, as setup computes it (1/256 pixel, y down).
    const double x = (clip[i].x / clip[i].w * 0.5 + 0.5) * v.width;
    const double y = (0.5 - clip[i].y / clip[i].w * 0.5) * v.height;
    sx[i] = std::round(x * kSubpixel) / (long double)kSubpixel;
    sy[i] = std::round(y * kSubpixel) / (long double)kSubpixel;
    sz[i] = clip[i].z / clip[i].w * 0.5 + 0.5;
  }
  std::vector<RasterTriangle> out;
  SetupCounts counts;
  setup_triangle(vp, clip, 0, out, counts);
  ASSERT_EQ(out.size(), 1u);
  const RasterTriangle& t = out[0];
  double worst = 0;
  int pixels = 0;
  for (int y = t.ymin; y <= t.ymax; ++y) {
    for (int x = t.xmin; x <= t.xmax; ++x) {
      // The plane through the snapped vertices at the pixel centre, in long double.
      const long double px = x + 0.5L, py = y + 0.5L;
      const long double d = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
      const long double b1 = ((px - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (py - sy[0])) / d;
      const long double b2 = ((sx[1] - sx[0]) * (py - sy[0]) - (px - sx[0]) * (sy[1] - sy[0])) / d;
      const long double exact = sz[0] + b1 * (sz[1] - sz[0]) + b2 * (sz[2] - sz[0]);
      worst = std::max(worst, double(std::fabs((long double)t.z.at(x, y) - exact)));
      ++pixels;
    }
  }
  ASSERT_GT(pixels, 4);
  EXPECT_LT(worst, 1e-14);
}

}  // namespace
}  // namespace vsd
