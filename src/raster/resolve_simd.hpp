// The exact-depth resolve of a row (rasterizer.hpp's resolve_pixels) in SIMD, dispatched at run
// time (Highway): each lane a pixel, its primitive's plane gathered, the pixel-centre ray's
// parameter where it meets the plane computed as resolve_pixels computes it, so the frame is the
// same bit for bit on every target. Runs of one primitive are a few pixels on real meshes; lanes do
// not care.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "raster/rasterizer.hpp"

namespace vsd {

// resolve_pixels over [x0, x1) of one row: winner[x - x0] is a primitive index or negative;
// face[x] and depth[x] are written where it is an index and, with `fill_empty`, set to -1 and
// +inf where it is not (else left). Returns the pixels resolved.
size_t resolve_row_simd(const RowRays& rays, std::span<const WorldPlane> planes,
                        std::span<const ResolvePrimitive> prims, int x0, int x1,
                        const int32_t* winner, int32_t* face, float* depth, bool fill_empty);

// depth[x] = Viewport::depth_of_key(key[x]) as a float, bit for bit, where key[x] is not `clear`,
// and +inf where it is, for x < n: a depth-only frame's row from its float depth buffer. Returns
// the pixels covered.
size_t depth_of_keys_simd(const Viewport& vp, const float* key, float clear, size_t n,
                          float* depth);

}  // namespace vsd
