// Pixel-centre rays for a view, with the per-view set-up done once (vsd::pixel_ray does it per
// call).
#pragma once

#include "vsd/camera.hpp"

namespace vsd {

class RayGenerator {
 public:
  explicit RayGenerator(const View& view);
  // The ray through image point (px, py) in pixel units; the direction's view-axis component is 1.
  PixelRay at(double px, double py) const;

 private:
  Camera camera_;
  CameraBasis basis_;
  glm::dvec3 sx_, sy_, corner_;
  bool perspective_;
};

}  // namespace vsd
