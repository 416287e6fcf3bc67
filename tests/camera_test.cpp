// vsd::validate(View): every bad camera is refused in plain words naming the field, in an order
// that names the cause (eye = target before the near/far it breaks), without overflow.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "vsd/camera.hpp"
#include "vsd/error.hpp"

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
  v.camera.far = 1e301;
  EXPECT_EQ(error_of(v), "(no error)");
  v.camera.eye = {1e-300, 0, 0};
  v.camera.target = {0, 0, 0};
  EXPECT_EQ(error_of(v), "(no error)");
}

}  // namespace
