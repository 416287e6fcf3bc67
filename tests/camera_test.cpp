// The camera. The automatic camera (frame_bounds) frames the bounds fully and tightly with the
// lens it is given, and the same way at every scale; vsd::validate(View) refuses every bad camera
// in plain words naming the field, in an order that names the cause (eye = target before the
// near/far it breaks), without overflow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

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

namespace {

std::string error_of(const vsd::View& v) {
  try {
    vsd::validate(v);
  } catch (const vsd::Error& e) {
    return e.what();
  }
  return "(no error)";
}

vsd::View good() {
  vsd::View v;
  v.camera.eye = {0, 0, 5};
  v.camera.target = {0, 0, 0};
  return v;
}

TEST(Camera, ValidateAcceptsAGoodView) { EXPECT_EQ(error_of(good()), "(no error)"); }

TEST(Camera, ErrorsArePlainWords) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*change)(vsd::View&, double, double);
    std::string expected;
  };
  const Case cases[] = {
      {[](vsd::View& v, double, double) { v.camera.target = v.camera.eye; },
       "camera: eye and target are the same point"},
      {[](vsd::View& v, double, double) {
         v.camera.up = {0, 0, 2};
       },
       "camera: up (0, 0, 2) is parallel to the view direction"},
      {[](vsd::View& v, double, double) {
         v.camera.up = {0, 0, 0};
       },
       "camera: up is zero"},
      {[](vsd::View& v, double, double) { v.camera.fovy = 200; },
       "camera: fovy must be in (0, 180) degrees, got 200"},
      {[](vsd::View& v, double, double n) { v.camera.fovy = n; },
       "camera: fovy must be in (0, 180) degrees, got nan"},
      {[](vsd::View& v, double, double) {
         v.camera.projection = vsd::Projection::kOrthographic;
         v.camera.ortho = -1;
       },
       "camera: ortho half-height must be > 0, got -1"},
      {[](vsd::View& v, double, double n) { v.camera.eye.y = n; }, "camera: eye is not finite"},
      {[](vsd::View& v, double i, double) { v.camera.target.x = i; },
       "camera: target is not finite"},
      {[](vsd::View& v, double, double) { v.camera.near = 0; }, "camera: near must be > 0, got 0"},
      {[](vsd::View& v, double i, double) { v.camera.far = i; }, "camera: far is not finite"},
      {[](vsd::View& v, double, double) { v.camera.near = 5, v.camera.far = 2; },
       "camera: near must be < far (near 5, far 2)"},
      {[](vsd::View& v, double, double) { v.camera.near = 1e-7, v.camera.far = 1e-7; },
       "camera: near must be < far (near 1e-07, far 1e-07)"},
      // The cause first: eye = target also leaves near/far meaningless.
      {[](vsd::View& v, double i, double) { v.camera.target = v.camera.eye, v.camera.near = i; },
       "camera: eye and target are the same point"},
  };
  for (const Case& c : cases) {
    vsd::View v = good();
    c.change(v, inf, nan);
    EXPECT_EQ(error_of(v), c.expected);
  }
}

// Finite but far: the direction checks scale before they square, so nothing overflows.
TEST(Camera, FarAwayFiniteCameraIsNotMistakenForParallelUp) {
  vsd::View v = good();
  v.camera.eye = {1e300, 0, 0};
  v.camera.far = 3e38;
  EXPECT_EQ(error_of(v), "(no error)");
  v.camera.eye = {1e-300, 0, 0};
  v.camera.target = {0, 0, 0};
  EXPECT_EQ(error_of(v), "(no error)");
}

}  // namespace
