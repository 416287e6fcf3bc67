// Conventions every algorithm obeys (docs/conventions.md), checked for each one the registry has.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"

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

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& a : algorithms()) names.push_back(a.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(EveryAlgorithm, Conventions, testing::ValuesIn(algorithm_names()),
                         [](const testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace vsd
