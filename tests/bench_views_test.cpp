// The benches' generated views: what they time must be the scene they name.
#include <gtest/gtest.h>

#include "../bench/bench_common.hpp"

namespace vsd {
namespace {

// The close view sees the whole of the bounds between near and far: kept from frame_bounds'
// farther eye, near cut the front of the armadillo away and the bench timed a mesh cut open.
TEST(BenchViews, CloseViewKeepsTheWholeBoundsBetweenNearAndFar) {
  const Bounds boxes[] = {{{-1, 0, 3}, {2, 1, 5}},
                          {{-60, -10, -30}, {60, 110, 40}},  // the armadillo's, about
                          {{0, 0, 0}, {1e-3, 5e-4, 2e-3}}};
  for (const Bounds& b : boxes) {
    const View v = bench::close_view(b, 1920, 1080);
    ASSERT_NO_THROW(validate(v));
    const View framed{frame_bounds(b, 1920.0 / 1080), 1920, 1080};
    EXPECT_LT(glm::length(v.camera.eye - v.camera.target),
              glm::length(framed.camera.eye - framed.camera.target) * 0.6);
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 p(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                         i & 4 ? b.max.z : b.min.z);
      const double d = view_depth(v.camera, p);
      EXPECT_GT(d, v.camera.near) << "corner " << i;
      EXPECT_LT(d, v.camera.far) << "corner " << i;
    }
  }
}

}  // namespace
}  // namespace vsd
