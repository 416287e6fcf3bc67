#include "core/backface.hpp"

namespace vsd {

Facing facing(const glm::dvec3& normal, const glm::dvec3& point, const Camera& camera) {
  const glm::dvec3 to_face = camera.projection == Projection::kPerspective
                                 ? point - camera.eye
                                 : camera_basis(camera).forward;
  const double d = glm::dot(normal, to_face);
  return d < 0 ? Facing::kFront : (d > 0 ? Facing::kBack : Facing::kEdgeOn);
}

std::vector<uint8_t> cull_faces(const FaceTable& faces, const Camera& camera, CullMode mode,
                                size_t& culled) {
  const size_t n = faces.normal.size();
  std::vector<uint8_t> drawn(n, 1);
  culled = 0;
  if (mode == CullMode::kNone) return drawn;
  const Facing cull = mode == CullMode::kBack ? Facing::kBack : Facing::kFront;
  for (size_t f = 0; f < n; ++f) {
    if (facing(faces.normal[f], faces.point[f], camera) == cull) {
      drawn[f] = 0;
      ++culled;
    }
  }
  return drawn;
}

}  // namespace vsd
