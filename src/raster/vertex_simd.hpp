// The rasteriser's per-vertex stage (raster/triangle_setup's project_vertex) in SIMD, dispatched
// at run time (Highway): each lane a vertex, transformed to clip space, outcoded against the view
// volume and projected to fixed point, every operation in project_vertex's order, so that the
// results are the same bit for bit on every target. Where the outcode is not 0 the projection is
// written too, and means nothing (project_vertex leaves it).
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "raster/triangle_setup.hpp"

namespace vsd {

// project_vertex of positions[i] into clip[i], code[i] and screen[i], for every i; a null `clip`
// is not written (the rasteriser computes the few clipped triangles' corners again, the same
// product, rather than write every vertex's).
void project_vertices_simd(const Viewport& vp, const glm::dmat4& mvp,
                           std::span<const glm::vec3> positions, glm::dvec4* clip, uint8_t* code,
                           ScreenVertex* screen);

}  // namespace vsd
