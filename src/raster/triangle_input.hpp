// A scene's triangles ready for the shared rasteriser: triangulated (core/triangle_scene), with the
// face table culling needs, each triangle's world plane for the exact-depth resolve and the
// rasteriser's input over them — what the z-buffer, the scan-line and the BSP's dynamic objects
// all prepare once per scene.
#pragma once

#include <cstdint>
#include <vector>

#include "core/face_table.hpp"
#include "core/huge_pages.hpp"
#include "core/triangle_scene.hpp"
#include "raster/rasterizer.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"
#include "vsd/options.hpp"

namespace vsd {

struct RasterScene {
  TriangleScene triangles;
  FaceTable faces;
  HugeVector<WorldPlane> planes;  // per triangle: the cross product of two edges
  RasterInput input;              // views `triangles`: scene order, nothing culled

  RasterScene() = default;
  RasterScene(const RasterScene&) = delete;  // `input` points into `triangles`
  RasterScene& operator=(const RasterScene&) = delete;

  // The mesh objects of `flat` (flatten(scene, ...)), in parallel.
  void build(const Scene& scene, FlatScene flat);

  // The input for a view: with back- or front-face culling, the faces culled are marked in
  // `drawn` (kept by the caller while the input is used) and counted in `culled`.
  RasterInput culled_input(const Camera& camera, CullMode mode, std::vector<uint8_t>& drawn,
                           size_t& culled) const;

  // The statistics every rasterising algorithm reports of its triangles: triangles,
  // faces_degenerate, faces_culled and the set-up counts (clipped, rejected, rasterized,
  // degenerate).
  void set_stats(Stats& stats, size_t culled, const SetupCounts& setup) const;
};

}  // namespace vsd
