// From visibility to colour.
#pragma once

#include <string>

#include "vsd/frame.hpp"
#include "vsd/scene.hpp"

namespace vsd {

enum class ShadeMode { kLambert, kFaceIds, kDepth };

// Fills frame.color. kLambert: flat Lambert shading of each face's material colour under the
// scene's directional light (normals from the face plane, facing the viewer). kFaceIds: a distinct
// false colour per face id. kDepth: near = white to far = black over the covered depth range.
void shade(Frame& frame, const Scene& scene, const View& view, ShadeMode mode);

}  // namespace vsd
