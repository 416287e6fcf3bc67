// Triangle setup for a whole frame, in parallel, and binning into horizontal bands of scan lines so
// that bands can be rasterised independently. Everything keeps the scene's triangle order inside
// each band, so a frame does not depend on the number of threads.
#pragma once

#include <cstdint>
#include <vector>

#include "core/triangle_scene.hpp"
#include "raster/triangle_setup.hpp"
#include "vsd/camera.hpp"

namespace vsd {

struct BinnedTriangles {
  int band_height = 0, bands = 0;
  // Set-up triangles in scene order, cut into fixed-size chunks of the input (not per thread).
  struct Chunk {
    std::vector<RasterTriangle> triangles;
    std::vector<uint32_t> band_begin;  // bands + 1 offsets into `order`
    std::vector<uint32_t> order;       // indices into `triangles`, grouped by band, in scene order
  };
  std::vector<Chunk> chunks;
  std::vector<glm::dvec4> clip;  // clip-space positions of the scene's vertices
  SetupCounts counts;

  // Calls fn(triangle) for every triangle overlapping `band`, in scene order.
  template <class Fn>
  void for_each_in_band(int band, Fn&& fn) const {
    constexpr uint32_t kAhead = 8;  // a band's triangles are scattered: fetch them early
    for (const Chunk& c : chunks) {
      const uint32_t end = c.band_begin[band + 1];
      for (uint32_t i = c.band_begin[band]; i < end; ++i) {
        if (i + kAhead < end) __builtin_prefetch(&c.triangles[c.order[i + kAhead]]);
        fn(c.triangles[c.order[i]]);
      }
    }
  }
};

// Transforms, clips and sets up every triangle whose face `drawn` keeps, then bins them by band,
// into `out` (whose storage is reused, so a sequence of frames allocates nothing). Runs on the
// calling thread's task arena.
void setup_and_bin(const TriangleScene& scene, const View& view, const std::vector<uint8_t>& drawn,
                   int band_height, BinnedTriangles& out);

}  // namespace vsd
