// The ray caster's space: the world moved by -shift and scaled by a power of two, so that the
// float tests see the scene's corners at coordinates of about 1 whatever the scene's size and
// place. Moving (where the scene is far from 0, by its centre rounded to float: Sterbenz makes
// each corner's difference exact) keeps a ray's origin near the scene at the precision of the
// scene's own size; scaling (exact, by a power of two) keeps the products of the watertight test
// (coordinates squared and cubed) inside float's range: at 1e13 their cubes overflow, at 1e-13
// they underflow. Directions are not scaled, so a distance t along a ray in ray space is the
// world's t times scale.
#pragma once

#include <glm/glm.hpp>

#include "vsd/camera.hpp"

namespace vsd::raycast {

struct RaySpace {
  glm::dvec3 shift{0.0};
  double scale = 1;  // a power of two

  glm::dvec3 to_ray(const glm::dvec3& world) const { return (world - shift) * scale; }
  glm::dvec3 to_world(const glm::dvec3& ray) const { return ray / scale + shift; }
  // World -> ray space.
  glm::dmat4 matrix() const;
};

// The ray space of a scene with these bounds: per axis, the centre rounded to float where the
// scene lies more than 4 half-extents from 0, else 0; then, where the largest coordinate left is
// outside [2^-20, 2^21), the power of two that brings it into [1, 2) (else 1).
RaySpace ray_space(const Bounds& bounds);

}  // namespace vsd::raycast
