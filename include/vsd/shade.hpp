// From visibility to colour.
#pragma once

#include <string>
#include <vector>

#include "vsd/export.hpp"
#include "vsd/frame.hpp"
#include "vsd/scene.hpp"

namespace vsd {

enum class ShadeMode { kLambert, kFaceIds, kDepth };

// Fills frame.color. kLambert: flat Lambert shading of each face's material colour under the
// scene's directional light (normals from the face plane, facing the viewer). kFaceIds: a distinct
// false colour per face id. kDepth: near = white to far = black over the covered depth range.
VSD_API void shade(Frame& frame, const Scene& scene, const View& view, ShadeMode mode);

// The colour kLambert gives each face id's polygons as seen from `view` (flat: one per face; a
// sphere's is its ambient colour), and the background's. Vector output (vsd::write_svg) is
// coloured with these, so it matches the PNG.
struct FlatColors {
  std::vector<Rgba8> face;
  Rgba8 background;
};
VSD_API FlatColors flat_colors(const Scene& scene, const View& view);

}  // namespace vsd
