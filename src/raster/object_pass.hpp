// Objects z-buffered into a frame another algorithm has already resolved: the split the Quake
// engine made (the lecture notes' "Example: Quake game engine"), where the static environment is
// drawn in the order a BSP tree gives, leaving colour and depth, and the moving objects are then
// z-buffered against that depth. Moving an object re-flattens only its own triangles; the
// environment's structure is kept.
//
// The pass depth-tests with the z-buffer's inner loop (raster/depth_test) in reversed float32
// depth, seeded per pixel from the depth the frame holds, and resolves the pixels the objects win
// exactly as the rasteriser does (face id, view-axis depth), so the merged frame follows every
// convention.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/rasterizer.hpp"
#include "raster/triangle_input.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"
#include "vsd/options.hpp"
#include "vsd/scene.hpp"

namespace vsd {

struct ObjectPassCounts {
  uint64_t triangles = 0;  // the objects' triangles
  uint64_t culled = 0;     // their faces back-face culled
  uint64_t shown = 0;      // pixels where an object is visible
  uint64_t uncovered = 0;  // of those, pixels the frame had as background
};

class ObjectPass {
 public:
  // Takes the scene's dynamic mesh objects (Object::dynamic), in world space, keeping the scene's
  // face ids.
  void set_objects(const Scene& scene);
  bool empty() const { return scene_.triangles.triangles.empty(); }

  // Draws the objects into `frame` (already resolved for `view`), in the caller's task arena.
  // With `shown`, pixels where an object wins are set to -2 there (for pictures).
  ObjectPassCounts draw(const View& view, CullMode cull, Frame& frame,
                        std::vector<int32_t>* shown = nullptr);

 private:
  RasterScene scene_;
  Rasterizer raster_;
  std::vector<float> depth_;     // reversed float32 depth keys
  std::vector<int32_t> winner_;  // per pixel: the winning triangle, -1 none
};

}  // namespace vsd
