#include "raster/rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

#include "core/bits.hpp"
#include "core/ray_generator.hpp"
#include "core/stream_store.hpp"
#include "raster/resolve_simd.hpp"
#include "raster/setup_simd.hpp"
#include "raster/vertex_simd.hpp"

namespace vsd {

namespace {

constexpr size_t kChunkPrimitives = 8192;
constexpr size_t kVertexBlock = 16384;

}  // namespace

namespace {

// n / d for 0 <= n < `limit`, as (n m) >> 42 with m = ceil(2^42 / d) when n, d < 2^21: exact,
// since m d - 2^42 < d keeps the error below n / 2^42 < 1 / d, less than the distance from n / d
// to the next integer. Pictures 2^21 pixels wide or high divide.
struct ExactDivider {
  ExactDivider(uint32_t divisor, uint32_t limit)
      : d(divisor),
        m(((uint64_t(1) << 42) + d - 1) / d),
        fast(d < (1u << 21) && limit <= (1u << 21)) {}
  int operator()(int n) const {
    return fast ? int((uint64_t(uint32_t(n)) * m) >> 42) : int(uint32_t(n) / d);
  }
  uint32_t d;
  uint64_t m;
  bool fast;
};

}  // namespace

void Rasterizer::setup(const View& view, const RasterInput& input, int tile_width, int tile_height,
                       bool reversed_z, bool area_bounds, int bin_margin) {
  project(view, input, reversed_z, area_bounds);
  setup_primitives(view, input, tile_width, tile_height, reversed_z, area_bounds, bin_margin);
}

void Rasterizer::project(const View& view, const RasterInput& input, bool reversed_z,
                         bool area_bounds) {
  const Viewport vp(view, reversed_z, area_bounds);
  const glm::dmat4 mvp = view_projection(view);
  // Every vertex once: its outcode against the view volume and where it is inside, its
  // projection to the image (shared by the triangles around it). Its clip-space position is not
  // kept: the few triangles that need clipping compute their corners' again (project_vertex's
  // product, the same bits), and writing every vertex's was a tenth of a small-triangle frame.
  const size_t vertices = input.positions.size();
  outcode_.resize(vertices);
  screen_.resize(vertices);
  tbb::parallel_for(size_t{0}, vertices, kVertexBlock, [&](size_t begin) {
    const size_t count = std::min(kVertexBlock, vertices - begin);
    project_vertices_simd(vp, mvp, input.positions.subspan(begin, count), nullptr, &outcode_[begin],
                          &screen_[begin]);
  });
}

void Rasterizer::project_none(const RasterInput& input) {
  const size_t vertices = input.positions.size();
  outcode_.resize(vertices);
  screen_.resize(vertices);
  projected_.assign(bit_words(vertices), 0);
}

void Rasterizer::project_used(const View& view, const RasterInput& input, bool reversed_z,
                              bool area_bounds) {
  const Viewport vp(view, reversed_z, area_bounds);
  const glm::dmat4 mvp = view_projection(view);
  to_project_.clear();
  for (const uint32_t prim : input.order) {
    const uint32_t first = input.offsets.empty() ? 3 * prim : input.offsets[prim];
    const uint32_t last = input.offsets.empty() ? first + 3 : input.offsets[prim + 1];
    for (uint32_t k = first; k < last; ++k) {
      const uint32_t v = input.corners[k];
      if (insert_bit(projected_, v)) to_project_.push_back(v);
    }
  }
  const size_t n = to_project_.size();
  gathered_.resize(n);
  gathered_code_.resize(n);
  gathered_screen_.resize(n);
  tbb::parallel_for(size_t{0}, n, kVertexBlock, [&](size_t begin) {
    const size_t count = std::min(kVertexBlock, n - begin);
    for (size_t i = begin; i < begin + count; ++i) gathered_[i] = input.positions[to_project_[i]];
    project_vertices_simd(vp, mvp, std::span(gathered_).subspan(begin, count), nullptr,
                          &gathered_code_[begin], &gathered_screen_[begin]);
    for (size_t i = begin; i < begin + count; ++i) {
      outcode_[to_project_[i]] = gathered_code_[i];
      screen_[to_project_[i]] = gathered_screen_[i];
    }
  });
}

void Rasterizer::setup_primitives(const View& view, const RasterInput& input, int tile_width,
                                  int tile_height, bool reversed_z, bool area_bounds,
                                  int bin_margin) {
  counts_ = SetupCounts{};
  width_ = view.width, height_ = view.height;
  tile_w_ = std::clamp(tile_width, 1, width_), tile_h_ = std::clamp(tile_height, 1, height_);
  tiles_x_ = (width_ + tile_w_ - 1) / tile_w_, tiles_y_ = (height_ + tile_h_ - 1) / tile_h_;
  const int tiles = tiles_x_ * tiles_y_;
  // A pixel's tile row and column: divisions by the tile's size, as a multiplication (binning
  // divided four times per triangle and pass, a tenth of a small-triangle frame).
  const ExactDivider by_row{uint32_t(tile_h_), uint32_t(height_)},
      by_column{uint32_t(tile_w_), uint32_t(width_)};
  const Viewport vp(view, reversed_z, area_bounds);
  const glm::dmat4 mvp = view_projection(view);
  const Camera& cam = view.camera;
  const auto clip_of = [&](uint32_t v) {
    return mvp * glm::dvec4(glm::dvec3(input.positions[v]), 1.0);
  };

  const size_t n = input.order.empty() ? input.primitives() : input.order.size();
  prims_.resize(input.primitives());
  const size_t n_chunks = (n + kChunkPrimitives - 1) / kChunkPrimitives;
  chunks_.resize(n_chunks);
  std::vector<SetupCounts> chunk_counts(n_chunks);
  tbb::parallel_for(size_t{0}, n_chunks, [&](size_t c) {
    Chunk& chunk = chunks_[c];
    SetupCounts& counts = chunk_counts[c];
    const size_t begin = c * kChunkPrimitives, end = std::min(n, begin + kChunkPrimitives);
    // Set up in drawing order into this thread's scratch, then stored by tile below.
    RasterTriangles& triangles = scratch_.local();
    triangles.clear();
    triangles.reserve(end - begin);
    const uint32_t* corner = input.corners.data();
    const auto primitive = [&](size_t s) {
      return uint32_t(input.order.empty() ? s : input.order[s]);
    };
    const auto first_corner = [&](uint32_t prim) {
      return input.offsets.empty() ? 3 * prim : input.offsets[prim];
    };
    SetupBatch batch;
    // A mesh's faces reach its vertices in no order the cache foresees: fetch them a few
    // primitives ahead (a triangle's three, a polygon's first three).
    constexpr size_t kAhead = 8;
    for (size_t s = begin; s < end; ++s) {
      if (s + kAhead < end) {
        const uint32_t ahead = first_corner(primitive(s + kAhead));
        for (uint32_t k = 0; k < 3; ++k) __builtin_prefetch(&screen_[corner[ahead + k]]);
      }
      const uint32_t prim = primitive(s);
      if (!input.drawn.empty() && !input.drawn[size_t(input.face[prim])]) continue;
      const uint32_t first = first_corner(prim);
      const uint32_t last = input.offsets.empty() ? first + 3 : input.offsets[prim + 1];
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (uint32_t k = first; k < last; ++k) {
        const double d = screen_[corner[k]].depth;
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      for (uint32_t k = first + 1; k + 1 < last; ++k) {
        const uint32_t a = corner[first], b = corner[k], c3 = corner[k + 1];
        const unsigned code_a = outcode_[a], code_b = outcode_[b], code_c = outcode_[c3];
        if (!(code_a | code_b | code_c)) {  // inside: projected already, set up in batches
          batch.add(a, b, c3, prim);
          if (batch.full())
            setup_projected_triangles_simd(vp, screen_.data(), batch, triangles, counts);
        } else if (code_a & code_b & code_c) {  // wholly outside one plane
          ++counts.rejected;
        } else {  // clipped, after the batch before it (drawing order)
          setup_projected_triangles_simd(vp, screen_.data(), batch, triangles, counts);
          const glm::dvec4 fan[3] = {clip_of(a), clip_of(b), clip_of(c3)};
          setup_triangle(vp, fan, prim, triangles, counts);
        }
      }
      // Within near and far (so positive), widened by a few float ulps so that the float range
      // holds every depth the primitive has.
      prims_[prim] = {{float(std::max(lo, cam.near) * (1 - 0x1p-22)),
                       float(std::min(hi, cam.far) * (1 + 0x1p-22))},
                      input.face.empty() ? -1 : input.face[prim]};
    }
    setup_projected_triangles_simd(vp, screen_.data(), batch, triangles, counts);
    // Counting sort by tile keeps the drawing order within each tile. The records themselves are
    // stored grouped by their first tile, so that a tile's depth test reads them nearly in
    // sequence (in drawing order they are scattered over the chunk, in a scene with no order
    // all of it): each is copied once, and a triangle over several tiles is referred to by each.
    struct Tiles {  // the tiles a triangle overlaps, inclusive; the first is (x0, y0)
      int x0, y0, x1, y1;
    };
    const auto tiles_under = [&](const RasterTriangle& r) {
      return Tiles{by_column(std::max(0, r.xmin - bin_margin)),
                   by_row(std::max(0, r.ymin - bin_margin)),
                   by_column(std::min(width_ - 1, r.xmax + bin_margin)),
                   by_row(std::min(height_ - 1, r.ymax + bin_margin))};
    };
    const auto first_tile = [&](const Tiles& b) { return size_t(b.y0 * tiles_x_ + b.x0); };
    const auto each_tile = [&](const Tiles& b, auto&& fn) {
      for (int ty = b.y0; ty <= b.y1; ++ty) {
        for (int tx = b.x0; tx <= b.x1; ++tx) fn(ty * tiles_x_ + tx);
      }
    };
    // Most triangles are in one tile or in two of a column (a band and the next): those without
    // a branch on which, since a triangle's crossing into the next band is a coin toss to the
    // branch predictor. `one` is the first tile's index, `two` the second's, or the first's again.
    const auto one_or_two = [&](const Tiles& b) { return b.x0 == b.x1 && b.y1 - b.y0 <= 1; };
    const auto second_tile = [&](const Tiles& b) { return size_t(b.y1 * tiles_x_ + b.x0); };
    chunk.tile_begin.assign(size_t(tiles) + 1, 0);
    chunk.first_begin.assign(size_t(tiles) + 1, 0);
    for (const RasterTriangle& r : triangles) {
      const Tiles b = tiles_under(r);
      const size_t one = first_tile(b);
      ++chunk.first_begin[one + 1];
      if (one_or_two(b)) {
        const size_t two = second_tile(b);
        ++chunk.tile_begin[one + 1];
        chunk.tile_begin[two + 1] += two != one;
      } else {
        each_tile(b, [&](int t) { ++chunk.tile_begin[size_t(t) + 1]; });
      }
    }
    for (int t = 0; t < tiles; ++t) {
      chunk.tile_begin[size_t(t) + 1] += chunk.tile_begin[size_t(t)];
      chunk.first_begin[size_t(t) + 1] += chunk.first_begin[size_t(t)];
    }
    chunk.triangles.resize(triangles.size());
    chunk.order.resize(chunk.tile_begin[size_t(tiles)]);
    // tile_begin[t] runs up to tile t's end while filling, then shifts back by one tile.
    for (const RasterTriangle& r : triangles) {
      const Tiles b = tiles_under(r);
      const size_t one = first_tile(b);
      const uint32_t at = chunk.first_begin[one]++;
      // Streamed: the chunks' records outgrow the cache, and a tile reads them only after
      // every chunk is set up (400k random triangles, 1 thread: 38.6 -> 37.5 ms).
      stream_store(&chunk.triangles[at], r);
      if (one_or_two(b)) {  // the second first: where it is the first again, one slot takes both
        const size_t two = second_tile(b);
        chunk.order[chunk.tile_begin[two]] = at;
        chunk.tile_begin[two] += two != one;
        chunk.order[chunk.tile_begin[one]++] = at;
      } else {
        each_tile(b, [&](int t) { chunk.order[chunk.tile_begin[size_t(t)]++] = at; });
      }
    }
    stream_fence();
    for (int t = tiles; t > 0; --t) chunk.tile_begin[size_t(t)] = chunk.tile_begin[size_t(t) - 1];
    chunk.tile_begin[0] = 0;
  });
  for (const SetupCounts& c : chunk_counts) counts_ += c;
}

size_t Rasterizer::resolve_span(const RayGenerator& rays, std::span<const WorldPlane> planes,
                                std::span<const ResolvePrimitive> prims, int y, int x0, int x1,
                                const int32_t* winner, int32_t* face, float* depth,
                                bool fill_empty) const {
  return resolve_row_simd(row_rays(rays, y), planes, prims, x0, x1, winner, face, depth,
                          fill_empty);
}

size_t Rasterizer::resolve(const View& view, std::span<const WorldPlane> planes, const TileRect& r,
                           Frame& frame) const {
  // The winners are frame.face itself: each row's are read before its ids are written.
  return resolve(view, planes, r, frame.face.data() + frame.pixel(r.x0, r.y0), size_t(frame.width),
                 frame);
}

size_t Rasterizer::resolve(const View& view, std::span<const WorldPlane> planes, const TileRect& r,
                           const int32_t* winner, size_t stride, Frame& frame) const {
  return resolve_rows(view, planes, prims_, r, winner, stride, frame);
}

size_t Rasterizer::resolve(const View& view, const WinnerTable& winners, const TileRect& r,
                           const int32_t* winner, size_t stride, Frame& frame) const {
  return resolve_rows(view, winners.planes_, winners.prims_, r, winner, stride, frame);
}

size_t Rasterizer::resolve_rows(const View& view, std::span<const WorldPlane> planes,
                                std::span<const ResolvePrimitive> prims, const TileRect& r,
                                const int32_t* winner, size_t stride, Frame& frame) const {
  const RayGenerator rays(view);
  size_t covered = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    covered += resolve_span(rays, planes, prims, y, r.x0, r.x1, winner + size_t(y - r.y0) * stride,
                            frame.face.data() + frame.pixel(0, y),
                            frame.depth.data() + frame.pixel(0, y), true);
  }
  return covered;
}

void Rasterizer::gather_winners(std::span<const WorldPlane> planes, WinnerTable& w) const {
  const size_t n = w.size_;
  w.planes_.resize(n);
  w.prims_.resize(n);
  // Enough loads in flight to hide the misses (8 ahead was 2 ms slower, 64 no better).
  constexpr size_t kAhead = 32;
  for (size_t s = 0; s < n; ++s) {
    if (s + kAhead < n) {
      __builtin_prefetch(&planes[w.prim_[s + kAhead]]);
      __builtin_prefetch(&prims_[w.prim_[s + kAhead]]);
    }
    w.planes_[s] = planes[w.prim_[s]];
    w.prims_[s] = prims_[w.prim_[s]];
  }
}

size_t Rasterizer::resolve_over(const View& view, std::span<const WorldPlane> planes,
                                const TileRect& r, const int32_t* winner, Frame& frame) const {
  const RayGenerator rays(view);
  size_t covered = 0;
  for (int y = r.y0; y < r.y1; ++y) {
    const size_t row = frame.pixel(0, y);
    covered += resolve_span(rays, planes, prims_, y, r.x0, r.x1, winner + row + r.x0,
                            frame.face.data() + row, frame.depth.data() + row, false);
  }
  return covered;
}

size_t Rasterizer::resolve_row(const RayGenerator& rays, std::span<const WorldPlane> planes, int y,
                               int32_t* face, float* depth) const {
  return resolve_span(rays, planes, prims_, y, 0, width_, face, face, depth, true);
}

}  // namespace vsd
