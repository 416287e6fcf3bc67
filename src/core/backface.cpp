#include "core/backface.hpp"

namespace vsd {

FacingTest::FacingTest(const Camera& camera)
    : perspective_(camera.projection == Projection::kPerspective),
      eye_(camera.eye),
      forward_(camera_basis(camera).forward) {}

Facing facing(const glm::dvec3& normal, const glm::dvec3& point, const Camera& camera) {
  return FacingTest(camera)(normal, point);
}

std::vector<uint8_t> cull_faces(const FaceTable& faces, const Camera& camera, CullMode mode,
                                size_t& culled) {
  const size_t n = faces.normal.size();
  std::vector<uint8_t> drawn(n, 1);
  culled = 0;
  if (mode == CullMode::kNone) return drawn;
  const Facing cull = mode == CullMode::kBack ? Facing::kBack : Facing::kFront;
  const FacingTest facing(camera);
  for (size_t f = 0; f < n; ++f) {
    if (facing(faces.normal[f], faces.point[f]) == cull) {
      drawn[f] = 0;
      ++culled;
    }
  }
  return drawn;
}

}  // namespace vsd
