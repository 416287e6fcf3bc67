// Triangle setup shared by the rasterisers: clip-space triangles are clipped (core/clip), projected
// to the image, snapped to fixed point and turned into exact integer edge functions plus plane
// equations for window z and for depth.
//
// Fill rule (binding, DESIGN.md §1): a pixel is covered when its centre (x+0.5, y+0.5) is inside
// the triangle; a centre exactly on an edge is covered only if that edge is a top or a left edge
// (D3D10 / OpenGL). Vertices snap to 1/256 pixel, so the edge functions are exact 64-bit integers
// and two triangles sharing an edge never both cover, nor both miss, a pixel centre on it.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/clip.hpp"
#include "core/huge_pages.hpp"
#include "vsd/camera.hpp"

namespace vsd {

inline constexpr int kSubpixelBits = 8;
inline constexpr int64_t kSubpixel = int64_t{1} << kSubpixelBits;
// Vertices are clipped to a guard band this far outside the image (pixels), which keeps fixed-point
// coordinates below 2^26 and edge-function products well inside 64 bits.
inline constexpr double kGuardBandPixels = 131072.0;

// A plane over integer pixel indices: c at the centre of its triangle's anchor pixel (xmin, ymin)
// and the steps a, b per pixel in x and y (RasterTriangle::z_at evaluates it). No default values:
// a record grown into a set-up array is left unwritten for the set-up to fill (zeroing it first
// was a write to memory about to be written, a twentieth of a small-triangle frame's set-up).
struct PixelPlane {
  double a, b, c;
};

struct RasterTriangle {
  // Edge i: E(px, py) = ea*px + eb*py + ec in 1/256-pixel units; the pixel centre is inside edge i
  // when E >= 0 (the top-left bias is folded into ec). ea and eb are differences of coordinates
  // inside the guard band, below 2^27, so 32 bits hold them (a smaller record: the set-up writes
  // every one to memory and the depth test reads it back); their products with coordinates,
  // and ec, take 64.
  int64_t ec[3];
  int32_t ea[3], eb[3];
  // Covered-pixel bounds, clamped to the image: the pixels whose centre the triangle may cover,
  // or with Viewport::area_bounds every pixel its area touches.
  int32_t xmin, xmax, ymin, ymax;
  PixelPlane z;   // the depth key: window z, or 1 - window z (Viewport::reversed)
  uint32_t prim;  // the primitive it belongs to (raster/rasterizer's input)
  // corner_key_floor of its corners' smallest key: no pixel's is smaller (a bound the masked
  // depth of the occlusion culler clamps its cells' farthest keys to, where the plane runs on
  // past the triangle).
  float z_min;

  // Window z at the centre of pixel (x, y).
  double z_at(int x, int y) const { return z.c + z.a * (x - xmin) + z.b * (y - ymin); }
  // Edge i's function at the centre of pixel (x, y): inside when >= 0.
  int64_t edge_at(int i, int x, int y) const {
    return ea[i] * (int64_t(x) * kSubpixel + kSubpixel / 2) +
           eb[i] * (int64_t(y) * kSubpixel + kSubpixel / 2) + ec[i];
  }
};
static_assert(sizeof(RasterTriangle) == 96);

// A float no larger than the key z: z less more than half a float step, rounded to nearest. No
// branch: rounding z down exactly took one per triangle, a coin toss to the branch predictor
// (the small-triangle test's frame 34 -> 37 ms); the SIMD set-up computes the same bits.
inline constexpr double kKeyFloorRelative = 0x1p-23, kKeyFloorAbsolute = 0x1p-140;
inline float corner_key_floor(double z) {
  return float(z - (std::abs(z) * kKeyFloorRelative + kKeyFloorAbsolute));
}

// Set-up triangles, whose emplace_back() leaves the record unwritten for the set-up to fill (a
// plain std::vector zeroes it first). Not a HugeVector: the rasteriser keeps one per chunk of
// 8192 primitives, about a megabyte each, and huge pages would double that.
using RasterTriangles = std::vector<RasterTriangle, DefaultInitAllocator<RasterTriangle>>;

// World to clip space for the view: its projection (with the picture's aspect) times its look-at.
inline glm::dmat4 view_projection(const View& view) {
  return projection_matrix(view.camera, double(view.width) / view.height) *
         view_matrix(view.camera);
}

// Per-view constants of the viewport transform.
struct Viewport {
  int width, height;
  std::array<glm::dvec4, 6> planes;  // the view volume with the guard band
  // The depth key interpolated over a triangle: window z in [0, 1] (0 = near), or with `reversed`
  // 1 - window z (1 = near) computed from the depth itself, n (f - d) / ((f - n) d) in perspective,
  // so its relative precision holds at any near / far (1 minus a window z that rounds to 1 in
  // double loses it all beyond far / near = 1e12).
  bool reversed = false, perspective = true;
  // Bounds for sub-pixel coverage (the A-buffer's masks): every pixel the triangle's area touches,
  // so a triangle that covers samples but no pixel centre is kept.
  bool area_bounds = false;
  double near = 0, far = 1;
  Viewport(const View& view, bool reversed_z, bool area = false);

  // The view-axis depth of a clip-space position.
  double depth_of(const glm::dvec4& c) const {
    return perspective ? c.w : 0.5 * (c.z * (far - near) + (far + near));
  }
  // The depth key of the view-axis depth d (near <= d <= far): what a triangle at that depth
  // interpolates, for a pass that depth-tests against depths another pass left.
  double depth_key(double d) const {
    const double z = perspective
                         ? (reversed ? near * (far - d) : far * (d - near)) / ((far - near) * d)
                         : (d - near) / (far - near);
    return !reversed || perspective ? z : 1.0 - z;
  }
  // Its inverse: the view-axis depth whose key is `key` (in [0, 1]), for a frame of depth alone.
  double depth_of_key(double key) const {
    if (!perspective) return near + (reversed ? 1.0 - key : key) * (far - near);
    return near * far / (reversed ? near + key * (far - near) : far - key * (far - near));
  }
};

struct SetupCounts {
  uint64_t clipped = 0;     // triangles that crossed a view-volume plane and were cut
  uint64_t rejected = 0;    // triangles wholly outside the view volume
  uint64_t rasterized = 0;  // triangles (after clipping) handed to scan conversion
  uint64_t degenerate = 0;  // zero area after snapping, or covering no pixel centre
  SetupCounts& operator+=(const SetupCounts& o) {
    clipped += o.clipped, rejected += o.rejected, rasterized += o.rasterized;
    degenerate += o.degenerate;
    return *this;
  }
};

// Sets up one clip-space triangle (corners in their original order); appends 0..7 RasterTriangles.
void setup_triangle(const Viewport& vp, const glm::dvec4 (&clip)[3], uint32_t prim,
                    RasterTriangles& out, SetupCounts& counts);

// A vertex inside the view volume (with its guard band) projected to the image: what
// setup_triangle computes per corner, done once per vertex when many triangles share it.
struct ScreenVertex {
  // Fixed point, 1/256 pixel, y down: inside the guard band, below 2^26 in magnitude, so 32 bits
  // (a vertex array of 24 bytes each instead of 32, written and read once a frame).
  int32_t x, y;
  double z;  // the depth key (Viewport::reversed)
  // Its view-axis depth (w in perspective, from z orthographically), beside the rest so that a
  // primitive's depth range costs no further cache miss; kept for vertices outside too.
  double depth;
};
static_assert(sizeof(ScreenVertex) == 24);
ScreenVertex to_screen(const Viewport& vp, const glm::dvec4& clip);
// What the rasteriser computes once per vertex: its clip-space position (mvp times the world
// position), its outcode against the view volume (vp.planes), its view-axis depth and, only where
// the outcode is 0, its projection (to_screen). The scalar reference of raster/vertex_simd.
void project_vertex(const Viewport& vp, const glm::dmat4& mvp, const glm::vec3& position,
                    glm::dvec4& clip, uint8_t& code, ScreenVertex& screen);
// setup_triangle for a triangle whose corners (in their original order) all lie inside the view
// volume: no clipping; appends 0 or 1 RasterTriangle. The scalar reference of raster/setup_simd,
// which the rasteriser uses (several triangles a vector).
void setup_projected_triangle(const Viewport& vp, const ScreenVertex (&corner)[3], uint32_t prim,
                              RasterTriangles& out, SetupCounts& counts);

}  // namespace vsd
