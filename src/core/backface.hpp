// Back-face culling as a pass any algorithm can use. The test takes the vector from the eye to the
// face (perspective) or the viewing direction (orthographic) against the face normal: a face is
// back-facing when that vector and its normal point the same way. The view-plane-normal shortcut
// (testing the normal's z in eye space) is wrong under perspective, so it is not used.
#pragma once

#include <cstdint>
#include <vector>

#include "core/face_table.hpp"
#include "vsd/camera.hpp"
#include "vsd/options.hpp"

namespace vsd {

enum class Facing : uint8_t { kFront, kBack, kEdgeOn };

// The test for one camera, its eye-to-face direction worked out once (orthographically the view
// direction, which facing() would normalise again for every face).
class FacingTest {
 public:
  explicit FacingTest(const Camera& camera);
  // The facing of a face with this normal through this point.
  Facing operator()(const glm::dvec3& normal, const glm::dvec3& point) const {
    const double d = glm::dot(normal, perspective_ ? point - eye_ : forward_);
    return d < 0 ? Facing::kFront : (d > 0 ? Facing::kBack : Facing::kEdgeOn);
  }

 private:
  bool perspective_;
  glm::dvec3 eye_, forward_;
};

// FacingTest(camera)(normal, point), for a single face.
Facing facing(const glm::dvec3& normal, const glm::dvec3& point, const Camera& camera);

// Per face id: 1 if the face is drawn under `mode`, 0 if culled. Faces seen exactly edge-on and
// degenerate faces are never culled (they cover no pixel centre anyway). `culled` gets the count.
std::vector<uint8_t> cull_faces(const FaceTable& faces, const Camera& camera, CullMode mode,
                                size_t& culled);

}  // namespace vsd
