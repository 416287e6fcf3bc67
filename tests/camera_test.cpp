// The automatic camera (frame_bounds): it frames the bounds fully and tightly with the lens it is
// given, and the same way at every scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vsd/camera.hpp"
#include "vsd/error.hpp"

namespace vsd {
namespace {

Bounds box(double scale, double offset) {
  Bounds b;
  b.add(glm::dvec3(-2.0, -0.6, -2.0) * scale + offset);
  b.add(glm::dvec3(2.0, 0.9, 2.0) * scale + offset);
  return b;
}

// The largest |x| and |y| in normalised device coordinates of the bounds' corners, and whether
// every corner lies between near and far.
struct Fit {
  double ndc = 0;
  bool inside_depth = true;
};
Fit fit(const Bounds& b, const Camera& c, double aspect) {
  const glm::dmat4 m = projection_matrix(c, aspect) * view_matrix(c);
  Fit f;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 p(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                       i & 4 ? b.max.z : b.min.z);
    const glm::dvec4 q = m * glm::dvec4(p, 1.0);
    f.ndc = std::max({f.ndc, std::abs(q.x / q.w), std::abs(q.y / q.w)});
    const double d = view_depth(c, p);
    f.inside_depth = f.inside_depth && d > c.near && d < c.far;
  }
  return f;
}

TEST(FrameBounds, FramesFullyAndTightlyWithTheGivenLens) {
  const Bounds b = box(1, 0);
  for (const double aspect : {0.5, 4.0 / 3.0, 3.0}) {
    for (const double fovy : {5.0, 45.0, 120.0, 170.0}) {
      Camera lens;
      lens.fovy = fovy;
      const Camera c = frame_bounds(b, aspect, lens);
      SCOPED_TRACE("fovy " + std::to_string(fovy) + ", aspect " + std::to_string(aspect));
      EXPECT_EQ(c.fovy, fovy);
      const Fit f = fit(b, c, aspect);
      EXPECT_LE(f.ndc, 1.0);
      EXPECT_GE(f.ndc, 0.9);
      EXPECT_TRUE(f.inside_depth);
    }
    Camera lens;
    lens.projection = Projection::kOrthographic;
    const Camera c = frame_bounds(b, aspect, lens);
    EXPECT_EQ(c.projection, Projection::kOrthographic);
    const Fit f = fit(b, c, aspect);
    EXPECT_LE(f.ndc, 1.0);
    EXPECT_GE(f.ndc, 0.9);
    EXPECT_TRUE(f.inside_depth);
  }
}

// The camera for the bounds scaled by s (and moved far away relative to their size) is the camera
// for the unit bounds, scaled and moved the same way.
TEST(FrameBounds, SameFramingAtEveryScale) {
  const Camera unit = frame_bounds(box(1, 0), 4.0 / 3.0);
  for (const double s : {1e-30, 1e-20, 1e-10, 1e-5, 1e5, 1e10, 1e13, 1e17, 1e20, 1e30, 1e37}) {
    for (const double offset : {0.0, 1e4 * s}) {
      SCOPED_TRACE("scale " + std::to_string(s) + ", offset " + std::to_string(offset));
      const Camera c = frame_bounds(box(s, offset), 4.0 / 3.0);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR((c.eye[k] - offset) / s, unit.eye[k], 1e-9 * glm::length(unit.eye));
        EXPECT_NEAR((c.target[k] - offset) / s, unit.target[k], 1e-9 * glm::length(unit.eye));
      }
      EXPECT_NEAR(c.near / s, unit.near, 1e-9 * unit.near);
      EXPECT_NEAR(c.far / s, unit.far, 1e-9 * unit.far);
      EXPECT_NEAR(c.ortho / s, unit.ortho, 1e-9 * unit.ortho);
    }
  }
}

// Depth is written as float: a far plane beyond the largest float is refused, saying what works.
TEST(Validate, FarBeyondTheLargestFloatIsRefused) {
  View v;
  v.camera.eye = {0, 0, 4e38};
  v.camera.near = 1e38;
  v.camera.far = 5e38;
  try {
    validate(v);
    ADD_FAILURE() << "far 5e38 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("largest float"), std::string::npos) << e.what();
  }
  v.camera.far = 3e38;
  EXPECT_NO_THROW(validate(v));
}

}  // namespace
}  // namespace vsd
