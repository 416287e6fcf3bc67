// Camera and view conventions (binding for every algorithm, test and tool):
//  - World is right-handed; look-at eye/target/up as gluLookAt.
//  - Perspective: vertical field of view fovy in degrees, aspect = width / height (gluPerspective).
//    Orthographic: ortho = vertical half-height of the view volume in world units.
//  - near < far, both positive distances along the viewing axis.
//  - Pixel (x, y): x to the right, y down, row 0 at the top; sampled at its centre (x+0.5, y+0.5).
//  - Depth is view-axis depth: distance from the eye along the viewing direction, positive in
//  front;
//    the background is +inf.
//  - Front faces are counter-clockwise as the viewer sees them.
#pragma once

#include <limits>

#include <glm/glm.hpp>

#include "vsd/export.hpp"

namespace vsd {

struct Bounds {
  glm::dvec3 min{std::numeric_limits<double>::infinity()};
  glm::dvec3 max{-std::numeric_limits<double>::infinity()};
  bool empty() const { return min.x > max.x; }
  void add(const glm::dvec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  glm::dvec3 center() const { return (min + max) * 0.5; }
  double radius() const { return glm::length(max - min) * 0.5; }
};

enum class Projection { kPerspective, kOrthographic };

struct Camera {
  glm::dvec3 eye{0.0, 0.0, 5.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  Projection projection = Projection::kPerspective;
  double fovy = 45.0;  // degrees, perspective
  double ortho = 1.0;  // half-height, orthographic
  double near = 0.1;
  double far = 100.0;
};

struct View {
  Camera camera;
  int width = 800;
  int height = 600;
};

// The camera's orthonormal frame: right, up, forward (forward points from eye towards target).
struct CameraBasis {
  glm::dvec3 right, up, forward;
};
VSD_API CameraBasis camera_basis(const Camera& camera);

VSD_API glm::dmat4 view_matrix(const Camera& camera);  // world -> eye (gluLookAt)
VSD_API glm::dmat4 projection_matrix(const Camera& camera,
                                     double aspect);  // eye -> clip (OpenGL style)

// View-axis depth of a world point.
VSD_API double view_depth(const Camera& camera, const glm::dvec3& world);

// The ray through the centre of pixel (x, y) (any real x, y in pixel units, e.g. x+0.5): origin and
// a direction whose component along the viewing axis is exactly 1, so the ray parameter t of a
// point equals its view-axis depth.
struct PixelRay {
  glm::dvec3 origin, direction;
};
VSD_API PixelRay pixel_ray(const View& view, double px, double py);

// Throws vsd::Error naming the bad field: width/height <= 0 or > 32768; then, as "camera: ...",
// non-finite values, eye == target, up zero or parallel to the view direction, fovy outside
// (0, 180), ortho <= 0, near <= 0 or near >= far (in that order: the cause before what it breaks).
VSD_API void validate(const View& view);

// A camera that frames `bounds` from a pleasant three-quarter view through `lens`: its projection
// and, in perspective, its fovy (the orthographic half-height is chosen to fit). Every corner of
// the bounds is inside the picture, the farthest out within 5% of its edge, and between near and
// far, which hug the bounds. The same at every scale: the camera for bounds scaled by s and
// moved is that camera scaled and moved.
VSD_API Camera frame_bounds(const Bounds& bounds, double aspect, const Camera& lens = Camera{});

}  // namespace vsd
