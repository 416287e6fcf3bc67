// Flat shading's colours for code that keeps the face table rather than the scene.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "core/face_table.hpp"
#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd {

// Per face id, the linear colour kLambert gives it as seen from `view`, before sRGB encoding (for
// algorithms that average colours over a pixel, as a supersampling ray caster averages radiance):
// `table` is face_table(scene, flatten(scene)), `materials` and `light` the scene's.
std::vector<glm::dvec3> face_linear_colors(const FaceTable& table,
                                           const std::vector<Material>& materials,
                                           const DirectionalLight& light, const View& view);

}  // namespace vsd
