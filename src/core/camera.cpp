#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "core/finite.hpp"
#include "core/ray_generator.hpp"
#include "vsd/camera.hpp"
#include "vsd/error.hpp"

namespace vsd {

CameraBasis camera_basis(const Camera& camera) {
  CameraBasis b;
  b.forward = glm::normalize(camera.target - camera.eye);
  b.right = glm::normalize(glm::cross(b.forward, camera.up));
  b.up = glm::cross(b.right, b.forward);
  return b;
}

glm::dmat4 view_matrix(const Camera& camera) {
  return glm::lookAt(camera.eye, camera.target, camera.up);
}

glm::dmat4 projection_matrix(const Camera& camera, double aspect) {
  if (camera.projection == Projection::kPerspective) {
    return glm::perspective(glm::radians(camera.fovy), aspect, camera.near, camera.far);
  }
  const double h = camera.ortho, w = camera.ortho * aspect;
  return glm::ortho(-w, w, -h, h, camera.near, camera.far);
}

double view_depth(const Camera& camera, const glm::dvec3& world) {
  return glm::dot(world - camera.eye, camera_basis(camera).forward);
}

PixelRay pixel_ray(const View& view, double px, double py) { return RayGenerator(view).at(px, py); }

RayGenerator::RayGenerator(const View& view)
    : camera_(view.camera), basis_(camera_basis(view.camera)) {
  const double aspect = double(view.width) / view.height;
  const Camera& c = view.camera;
  const double half_h =
      c.projection == Projection::kPerspective ? std::tan(glm::radians(c.fovy) * 0.5) : c.ortho;
  // Normalised device coordinates of a sample: nx = 2 px / W - 1 (right), ny = 1 - 2 py / H (up).
  sx_ = basis_.right * (2.0 * half_h * aspect / view.width);
  sy_ = basis_.up * (-2.0 * half_h / view.height);
  corner_ = basis_.up * half_h - basis_.right * (half_h * aspect);
  perspective_ = c.projection == Projection::kPerspective;
}

PixelRay RayGenerator::at(double px, double py) const {
  const glm::dvec3 offset = corner_ + sx_ * px + sy_ * py;
  if (perspective_) return {camera_.eye, basis_.forward + offset};
  return {camera_.eye + offset, basis_.forward};
}

namespace {

// A number as the user wrote it, not std::to_string's six fixed decimals (1e-07, not 0.000000).
std::string num(double x) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", x);
  return s;
}

// v / |v| without squaring huge or tiny components (glm::length(1e300) overflows to inf); zero
// stays zero.
glm::dvec3 unit(const glm::dvec3& v) {
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  return m > 0 ? glm::normalize(v / m) : glm::dvec3(0.0);
}

void fail(const std::string& why) { throw Error("camera: " + why); }

}  // namespace

// The order names the cause: the automatic camera places the eye through the lens, and a camera
// without a direction makes near/far meaningless.
void validate(const View& view) {
  const Camera& c = view.camera;
  if (view.width <= 0) throw Error("width must be > 0 (got " + std::to_string(view.width) + ")");
  if (view.height <= 0) throw Error("height must be > 0 (got " + std::to_string(view.height) + ")");
  if (view.width > 32768 || view.height > 32768) {
    throw Error("width and height must be at most 32768 (got " + std::to_string(view.width) + "x" +
                std::to_string(view.height) + ")");
  }
  if (c.projection == Projection::kPerspective && !(c.fovy > 0 && c.fovy < 180)) {
    fail("fovy must be in (0, 180) degrees, got " + num(c.fovy));
  }
  if (c.projection == Projection::kOrthographic && !(std::isfinite(c.ortho) && c.ortho > 0)) {
    fail("ortho half-height must be > 0, got " + num(c.ortho));
  }
  if (!finite(c.eye)) fail("eye is not finite");
  if (!finite(c.target)) fail("target is not finite");
  if (!finite(c.up)) fail("up is not finite");
  const glm::dvec3 forward = unit(c.target - c.eye);
  if (forward == glm::dvec3(0.0)) fail("eye and target are the same point");
  const glm::dvec3 up = unit(c.up);
  if (up == glm::dvec3(0.0)) fail("up is zero");
  if (glm::length(glm::cross(forward, up)) < 1e-9) {
    fail("up (" + num(c.up.x) + ", " + num(c.up.y) + ", " + num(c.up.z) +
         ") is parallel to the view direction");
  }
  if (!std::isfinite(c.near)) fail("near is not finite");
  if (!std::isfinite(c.far)) fail("far is not finite");
  if (!(c.near > 0)) fail("near must be > 0, got " + num(c.near));
  if (!(c.near < c.far))
    fail("near must be < far (near " + num(c.near) + ", far " + num(c.far) + ")");
  if (c.far > std::numeric_limits<float>::max()) {
    fail("far " + num(c.far) + " is beyond the largest float (" +
         num(std::numeric_limits<float>::max()) +
         "), in which depth is written: give a smaller far or scale the scene down");
  }
}

Camera frame_bounds(const Bounds& bounds, double aspect, const Camera& lens) {
  Camera c;
  c.projection = lens.projection;
  c.fovy = lens.fovy;
  if (bounds.empty()) return c;
  const glm::dvec3 center = bounds.center();
  // Everything below is relative to the bounds' size, so the framing is the same at every scale;
  // bounds of no size (a point) get one relative to their distance from the origin.
  const glm::dvec3 extent = glm::abs(center) + 1.0;
  const double radius =
      bounds.radius() > 0 ? bounds.radius() : std::max({extent.x, extent.y, extent.z}) * 0x1p-20;
  // Three-quarter view from the front-right and a little above, the classic product shot. The
  // basis comes from the direction alone: center + dir rounds to center far from the origin.
  const glm::dvec3 dir = glm::normalize(glm::dvec3(0.55, 0.45, 1.0));
  c.up = glm::dvec3(0, 1, 0);
  Camera axis;
  axis.eye = dir;
  axis.target = glm::dvec3(0.0);
  const CameraBasis b = camera_basis(axis);
  // The nearest eye distance at which every corner of the box is inside the view, with a 5% margin
  // on the picture (not on the distance, which at a wide fovy would leave much more).
  const double tan_y = std::tan(glm::radians(c.fovy) * 0.5) / 1.05, tan_x = tan_y * aspect;
  double dist = 0, half_height = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 p =
        glm::dvec3(i & 1 ? bounds.max.x : bounds.min.x, i & 2 ? bounds.max.y : bounds.min.y,
                   i & 4 ? bounds.max.z : bounds.min.z) -
        center;
    const double x = std::abs(glm::dot(p, b.right)), y = std::abs(glm::dot(p, b.up));
    const double toward_eye = -glm::dot(p, b.forward);
    dist = std::max({dist, toward_eye + x / tan_x, toward_eye + y / tan_y});
    half_height = std::max({half_height, y, x / aspect});
  }
  dist = std::max(dist, radius * 1e-3);
  c.target = center;
  c.eye = center + dir * dist;
  c.near = std::max(dist - radius * 1.1, dist * 1e-3);
  c.far = dist + radius * 1.1;
  c.ortho = std::max(half_height * 1.05, radius * 1e-3);
  return c;
}

}  // namespace vsd
