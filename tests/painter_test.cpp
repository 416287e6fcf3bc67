// The painter: fragments cut in double keep their cuts' precision far from the origin.
#include <gtest/gtest.h>

#include <vector>

#include "core/fragments.hpp"
#include "core/plane_split.hpp"
#include "raster/painter.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"

namespace vsd {
namespace {

// A triangle with a slanted edge, one unit across, 10^6 from the origin, cut in two by a plane
// across the slanted edge: painted, the two pieces cover exactly the whole's pixels. (Rounding the
// pieces' new corners to float there, a sixteenth of a unit, moved the cut off the slanted edge
// by a dozen pixels: a notch of background or a bump past the edge.)
TEST(Painter, PiecesOfACutFarFromTheOriginCoverTheWholeExactly) {
  const glm::dvec3 o(1e6, 1e6, 1e6);
  const std::vector<glm::dvec3> whole = {
      o + glm::dvec3(-0.5, -0.5, 0), o + glm::dvec3(0.5, -0.5, 0), o + glm::dvec3(-0.5, 0.3, 0)};
  const Plane plane = supporting_plane(whole);
  const Plane cut{glm::normalize(glm::dvec3(1, 0.3, 0)), 0};
  const Plane at{cut.normal, -glm::dot(cut.normal, o + glm::dvec3(0.0123, 0, 0))};
  std::vector<glm::dvec3> front, back;
  ASSERT_EQ(split_polygon(whole, at, 1e-9, front, back), PolygonSide::kSpanning);

  View v;
  v.width = v.height = 256;
  v.camera.eye = o + glm::dvec3(0, 0, 3);
  v.camera.target = o;
  v.camera.fovy = 30;
  v.camera.near = 1;
  v.camera.far = 10;
  Painter painter;
  Fragments one, two;
  one.add(0, plane, whole);
  two.add(0, plane, front);
  two.add(0, plane, back);
  const std::vector<uint32_t> order1 = {0}, order2 = {0, 1};
  painter.set_fragments(one);
  Frame a, b;
  painter.paint(v, order1, a);
  painter.set_fragments(two);
  const PaintCounts counts = painter.paint(v, order2, b);
  size_t covered = 0, differ = 0;
  for (size_t i = 0; i < a.face.size(); ++i) {
    covered += a.face[i] >= 0;
    differ += a.face[i] != b.face[i];
  }
  EXPECT_GT(covered, 5000u);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(counts.painted, covered);  // the pieces do not overlap
}

}  // namespace
}  // namespace vsd
