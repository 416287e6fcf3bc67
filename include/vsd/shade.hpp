// From visibility to colour.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/export.hpp"
#include "vsd/frame.hpp"
#include "vsd/options.hpp"
#include "vsd/scene.hpp"

namespace vsd {

enum class ShadeMode { kLambert, kFaceIds, kDepth };

// Fills frame.color. kLambert: flat Lambert shading of each face's material colour under the
// scene's directional light (normals from the face plane, facing the viewer). kFaceIds: a distinct
// false colour per face id. kDepth: near = white to far = black over the covered depth range.
VSD_API void shade(Frame& frame, const Scene& scene, const View& view, ShadeMode mode);

// Colours one row at a time exactly as shade() colours the whole frame, for a streamed render
// (RenderOptions::rows): kLambert and kFaceIds only, since kDepth needs the whole frame's depth
// range (the constructor throws vsd::Error for it). Made once per scene and view (kLambert
// prepares each face's colour) and keeping a reference to the scene, which must outlive it;
// shade() may be called from any thread.
class VSD_API RowShader {
 public:
  RowShader(const Scene& scene, const View& view, ShadeMode mode);
  ~RowShader();
  RowShader(const RowShader&) = delete;
  RowShader& operator=(const RowShader&) = delete;

  // Fills `color` (the row's width) from the row's face ids and depths.
  void shade(const FrameRow& row, std::span<Rgba8> color) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The colour kLambert gives each face id's polygons as seen from `view` (flat: one per face; a
// sphere's is its ambient colour), and the background's. Vector output (vsd::write_svg) is
// coloured with these, so it matches the PNG.
struct FlatColors {
  std::vector<Rgba8> face;
  Rgba8 background;
};
VSD_API FlatColors flat_colors(const Scene& scene, const View& view);

// Linear RGB in [0, 1] (clamped) to 8-bit sRGB (IEC 61966-2-1), opaque.
VSD_API uint8_t encode_srgb(double linear);
VSD_API Rgba8 encode_srgb(const glm::dvec3& linear);

}  // namespace vsd
