// Reference visibility from Embree 3: one ray per pixel centre (vsd::pixel_ray), robust traversal,
// the closest hit between the near and far planes. Triangles only (spheres are not in a
// TriangleScene).
#pragma once

#include <memory>

#include "core/triangle_scene.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"

namespace vsd {

// Builds the BVH once; render() may then be called for any number of views.
class EmbreeRenderer {
 public:
  explicit EmbreeRenderer(const TriangleScene& scene);
  ~EmbreeRenderer();
  EmbreeRenderer(const EmbreeRenderer&) = delete;
  EmbreeRenderer& operator=(const EmbreeRenderer&) = delete;

  Frame render(const View& view) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot: build and render.
Frame embree_render(const TriangleScene& scene, const View& view);

}  // namespace vsd
