#include "raster/object_pass.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "raster/depth_format.hpp"
#include "raster/depth_test.hpp"
#include "raster/triangle_input.hpp"
#include "raster/triangle_setup.hpp"

namespace vsd {

namespace {

constexpr int kTileSize = 64;
using Key = DepthTraits<DepthFormat::kReversedFloat32>;

}  // namespace

void ObjectPass::set_objects(const Scene& scene) {
  scene_.build(scene, flatten(scene, ObjectSet::kDynamic));
}

ObjectPassCounts ObjectPass::draw(const View& view, CullMode cull, Frame& frame,
                                  std::vector<int32_t>* shown) {
  ObjectPassCounts counts;
  counts.triangles = scene_.triangles.triangles.size();
  if (empty()) return counts;
  std::vector<uint8_t> drawn;
  size_t culled = 0;
  const RasterInput input = scene_.culled_input(view.camera, cull, drawn, culled);
  counts.culled = culled;
  const int w = view.width;
  depth_.resize(frame.face.size());
  winner_.resize(frame.face.size());
  raster_.setup(view, input, kTileSize, kTileSize, Key::kReversed);
  const Viewport vp(view, Key::kReversed);
  std::vector<ObjectPassCounts> tile_counts(size_t(raster_.tiles()));
  tbb::parallel_for(0, raster_.tiles(), [&](int tile) {
    if (raster_.tile_triangles(tile) == 0) return;
    const TileRect r = raster_.tile(tile);
    for (int y = r.y0; y < r.y1; ++y) {
      for (size_t p = frame.pixel(r.x0, y), end = p + size_t(r.x1 - r.x0); p < end; ++p) {
        depth_[p] = frame.face[p] >= 0 ? Key::encode(vp.depth_key(frame.depth[p])) : Key::kClear;
        winner_[p] = -1;
      }
    }
    DepthTestCounts tested;
    depth_test_tile<Key>(raster_, tile, r,
                         {depth_.data(), winner_.data(), nullptr, 0, 0, w, depth_.size()}, tested);
    ObjectPassCounts& c = tile_counts[size_t(tile)];
    for (int y = r.y0; y < r.y1; ++y) {
      for (size_t p = frame.pixel(r.x0, y), end = p + size_t(r.x1 - r.x0); p < end; ++p) {
        if (winner_[p] < 0) continue;
        c.uncovered += frame.face[p] < 0;
        if (shown) (*shown)[p] = -2;
      }
    }
    c.shown = raster_.resolve_over(view, scene_.planes, r, winner_.data(), frame);
  });
  for (const ObjectPassCounts& c : tile_counts)
    counts.shown += c.shown, counts.uncovered += c.uncovered;
  return counts;
}

}  // namespace vsd
