#include "raster/binning.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

namespace vsd {

namespace {
constexpr size_t kChunkTriangles = 8192;
}

void setup_and_bin(const TriangleScene& scene, const View& view, const std::vector<uint8_t>& drawn,
                   int band_height, BinnedTriangles& out) {
  out.counts = SetupCounts{};
  out.band_height = band_height;
  out.bands = (view.height + band_height - 1) / band_height;
  const Viewport vp(view);
  const glm::dmat4 mvp =
      projection_matrix(view.camera, double(view.width) / view.height) * view_matrix(view.camera);

  std::vector<glm::dvec4>& clip = out.clip;
  clip.resize(scene.flat.positions.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, clip.size(), 16384), [&](const auto& r) {
    for (size_t i = r.begin(); i < r.end(); ++i)
      clip[i] = mvp * glm::dvec4(glm::dvec3(scene.flat.positions[i]), 1.0);
  });

  const size_t n_tri = scene.triangles.size();
  const size_t n_chunks = (n_tri + kChunkTriangles - 1) / kChunkTriangles;
  out.chunks.resize(n_chunks);
  std::vector<SetupCounts> chunk_counts(n_chunks);
  tbb::parallel_for(size_t{0}, n_chunks, [&](size_t c) {
    BinnedTriangles::Chunk& chunk = out.chunks[c];
    SetupCounts& counts = chunk_counts[c];
    const size_t begin = c * kChunkTriangles, end = std::min(n_tri, begin + kChunkTriangles);
    chunk.triangles.clear();
    chunk.triangles.reserve(end - begin);
    for (size_t t = begin; t < end; ++t) {
      if (!drawn[scene.tri_face[t]]) continue;
      const glm::uvec3& tri = scene.triangles[t];
      const glm::dvec4 corners[3] = {clip[tri.x], clip[tri.y], clip[tri.z]};
      setup_triangle(vp, corners, static_cast<uint32_t>(t), chunk.triangles, counts);
    }
    // Counting sort by band keeps scene order within each band.
    chunk.band_begin.assign(out.bands + 1, 0);
    for (const RasterTriangle& r : chunk.triangles) {
      for (int b = r.ymin / band_height; b <= r.ymax / band_height; ++b) ++chunk.band_begin[b + 1];
    }
    for (int b = 0; b < out.bands; ++b) chunk.band_begin[b + 1] += chunk.band_begin[b];
    chunk.order.resize(chunk.band_begin[out.bands]);
    for (uint32_t i = 0; i < chunk.triangles.size();
         ++i) {  // band_begin[b] runs up to band b's end
      const RasterTriangle& r = chunk.triangles[i];
      for (int b = r.ymin / band_height; b <= r.ymax / band_height; ++b)
        chunk.order[chunk.band_begin[b]++] = i;
    }
    for (int b = out.bands; b > 0; --b) chunk.band_begin[b] = chunk.band_begin[b - 1];
    chunk.band_begin[0] = 0;
  });
  for (const SetupCounts& c : chunk_counts) {
    out.counts.clipped += c.clipped;
    out.counts.rejected += c.rejected;
    out.counts.rasterized += c.rasterized;
    out.counts.degenerate += c.degenerate;
  }
}

}  // namespace vsd
