// A world-space box as the view sees it, for tests against a z-pyramid (the hierarchical z-buffer's
// nodes, the occlusion culler's boxes): outside the view volume, across its near plane (where it
// cannot be culled), or on screen with the rectangle of pixels whose centres it may cover and the
// depth key of its nearest point.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>

#include "core/float_step.hpp"
#include "raster/triangle_setup.hpp"

namespace vsd {

struct ScreenBox {
  enum Kind { kOutside, kOnScreen, kAcrossNear } kind;
  // Inclusive pixel indices, widened by a pixel each way for the rasteriser's snapping; may reach
  // one pixel past the picture.
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  // The reversed-Z key of its nearest point rounded up a float step (triangles' keys are rounded
  // to nearest), so a triangle of the box never has a larger one.
  float key = 0;
  double near = 0;  // the view-axis depth of its nearest corner
};

// The box [lo, hi] through `mvp` (view_projection(view)) and `vp` (reversed-Z) for a w x h
// picture: its eight corners in double.
inline ScreenBox screen_box(const glm::dvec3& lo, const glm::dvec3& hi, const Viewport& vp,
                            const glm::dmat4& mvp, int w, int h) {
  double sx0 = std::numeric_limits<double>::infinity(), sy0 = sx0, sx1 = -sx0, sy1 = -sx0;
  double d_lo = std::numeric_limits<double>::infinity(), d_hi = -d_lo;
  // The corner at the box's low end, and the steps to the others along each axis (the matrix's
  // columns scaled): clip space is affine in the position.
  const glm::dvec4 c0 = mvp * glm::dvec4(lo, 1.0);
  const glm::dvec4 step[3] = {mvp[0] * (hi.x - lo.x), mvp[1] * (hi.y - lo.y),
                              mvp[2] * (hi.z - lo.z)};
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 c = c0 + (k & 1 ? step[0] : glm::dvec4(0.0)) +
                         (k & 2 ? step[1] : glm::dvec4(0.0)) + (k & 4 ? step[2] : glm::dvec4(0.0));
    const double d = vp.depth_of(c);
    d_lo = std::min(d_lo, d), d_hi = std::max(d_hi, d);
    if (!(c.w > 0)) continue;
    const double sx = (c.x / c.w * 0.5 + 0.5) * w, sy = (0.5 - c.y / c.w * 0.5) * h;
    sx0 = std::min(sx0, sx), sx1 = std::max(sx1, sx);
    sy0 = std::min(sy0, sy), sy1 = std::max(sy1, sy);
  }
  if (!(d_hi >= vp.near) || !(d_lo <= vp.far)) return {ScreenBox::kOutside};
  if (!(d_lo > vp.near)) return {ScreenBox::kAcrossNear};
  // Pixel x's centre x + 0.5 within [sx0, sx1], a pixel wider each way.
  ScreenBox b{ScreenBox::kOnScreen};
  b.near = d_lo;
  b.x0 = int(std::max(-1.0, std::floor(sx0 - 0.5))) - 1;
  b.x1 = int(std::min(double(w), std::ceil(sx1 - 0.5))) + 1;
  b.y0 = int(std::max(-1.0, std::floor(sy0 - 0.5))) - 1;
  b.y1 = int(std::min(double(h), std::ceil(sy1 - 0.5))) + 1;
  if (b.x1 < 0 || b.y1 < 0 || b.x0 >= w || b.y0 >= h) return {ScreenBox::kOutside};
  b.key = next_up(float(vp.depth_key(d_lo)));
  return b;
}

}  // namespace vsd
