// A triangulated scene (core/triangle_scene) as the rasteriser's input: its triangles in scene
// order, and their world planes for the exact-depth resolve.
#pragma once

#include <vector>

#include "core/triangle_scene.hpp"
#include "raster/rasterizer.hpp"

namespace vsd {

// Views `scene`'s arrays (which must outlive the input).
RasterInput triangle_input(const TriangleScene& scene);

// Per triangle, its plane (unnormalised cross product of two edges), in parallel.
std::vector<WorldPlane> triangle_planes(const TriangleScene& scene);

}  // namespace vsd
