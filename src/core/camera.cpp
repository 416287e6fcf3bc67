#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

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
bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
}  // namespace

void validate(const View& view) {
  const Camera& c = view.camera;
  if (view.width <= 0) throw Error("width must be > 0 (got " + std::to_string(view.width) + ")");
  if (view.height <= 0) throw Error("height must be > 0 (got " + std::to_string(view.height) + ")");
  if (view.width > 32768 || view.height > 32768) {
    throw Error("width and height must be at most 32768 (got " + std::to_string(view.width) + "x" +
                std::to_string(view.height) + ")");
  }
  if (!finite(c.eye)) throw Error("camera eye is not finite");
  if (!finite(c.target)) throw Error("camera target is not finite");
  if (!finite(c.up)) throw Error("camera up is not finite");
  if (!std::isfinite(c.near) || c.near <= 0) {
    throw Error("near must be > 0 (got " + std::to_string(c.near) + ")");
  }
  if (!std::isfinite(c.far) || c.near >= c.far) {
    throw Error("near must be < far (got near " + std::to_string(c.near) + ", far " +
                std::to_string(c.far) + ")");
  }
  if (c.far > std::numeric_limits<float>::max()) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "far %.3g is beyond the largest float (%.3g), in which depth is written: give a "
                  "smaller far or scale the scene down",
                  c.far, double(std::numeric_limits<float>::max()));
    throw Error(text);
  }
  const glm::dvec3 d = c.target - c.eye;
  if (glm::length(d) == 0) throw Error("camera eye and target are the same point");
  if (glm::length(c.up) == 0 || glm::length(glm::cross(glm::normalize(d), c.up)) < 1e-9) {
    throw Error("camera up must not be zero or parallel to the view direction");
  }
  if (c.projection == Projection::kPerspective && !(c.fovy > 0 && c.fovy < 180)) {
    throw Error("fovy must be in (0, 180) degrees (got " + std::to_string(c.fovy) + ")");
  }
  if (c.projection == Projection::kOrthographic && !(std::isfinite(c.ortho) && c.ortho > 0)) {
    throw Error("ortho half-height must be > 0 (got " + std::to_string(c.ortho) + ")");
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
