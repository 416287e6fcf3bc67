#include "raster/painter.hpp"

#include <algorithm>
#include <limits>

#include <tbb/parallel_for.h>

#include "core/clip.hpp"

namespace vsd {

void Painter::set_fragments(const Fragments& fragments) {
  const size_t n = fragments.size();
  centre_ = bounds_centre(fragments);
  positions_.resize(fragments.points.size());
  corners_.resize(fragments.points.size());
  for (size_t i = 0; i < positions_.size(); ++i) {
    positions_[i] = glm::vec3(fragments.points[i] - centre_);
    corners_[i] = static_cast<uint32_t>(i);
  }
  offsets_.assign(fragments.offsets.begin(), fragments.offsets.end());
  face_.assign(fragments.face.begin(), fragments.face.end());
  planes_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Plane& p = fragments.plane[i];
    planes_[i] = {p.normal, -(p.offset + glm::dot(p.normal, centre_))};
  }
}

PaintCounts Painter::paint(const View& world_view, std::span<const uint32_t> order, Frame& frame,
                           bool front_to_back, std::vector<int32_t>* winners) {
  // The same picture, with the scene and the camera moved by -centre_.
  View view = world_view;
  view.camera.eye -= centre_;
  view.camera.target -= centre_;
  frame.reshape(view.width, view.height);
  RasterInput input;
  input.positions = positions_;
  input.corners = corners_;
  input.offsets = offsets_;
  input.order = order;
  input.face = face_;
  PaintCounts counts;
  if (winners) winners->assign(frame.face.size(), -1);
  if (order.empty()) {
    std::fill(frame.face.begin(), frame.face.end(), -1);
    std::fill(frame.depth.begin(), frame.depth.end(), std::numeric_limits<float>::infinity());
    return counts;
  }
  // Bands of 16 scan lines.
  raster_.setup(view, input, view.width, 16);
  std::vector<PaintCounts> tile_counts(size_t(raster_.tiles()));
  const int w = view.width;
  tbb::parallel_for(0, raster_.tiles(), [&](int tile) {
    const TileRect r = raster_.tile(tile);
    int32_t* winner = frame.face.data();
    for (int y = r.y0; y < r.y1; ++y) {
      std::fill(winner + size_t(y) * w + r.x0, winner + size_t(y) * w + r.x1, -1);
    }
    PaintCounts& c = tile_counts[size_t(tile)];
    raster_.for_each_triangle(tile, [&](const RasterTriangle& t) {
      Rasterizer::for_each_span(t, r, [&](int y, int x0, int x1) {
        int32_t* row = winner + size_t(y) * w;
        if (!front_to_back) {
          std::fill(row + x0, row + x1 + 1, int32_t(t.prim));
          c.painted += uint64_t(x1 - x0 + 1);
          return;
        }
        for (int x = x0; x <= x1; ++x) {
          if (row[x] < 0) row[x] = int32_t(t.prim), ++c.painted;
        }
      });
    });
    if (winners) {
      for (int y = r.y0; y < r.y1; ++y) {
        std::copy(winner + size_t(y) * w + r.x0, winner + size_t(y) * w + r.x1,
                  winners->data() + size_t(y) * w + r.x0);
      }
    }
    c.covered = raster_.resolve(view, planes_, r, frame);
  });
  for (const PaintCounts& c : tile_counts) counts.painted += c.painted, counts.covered += c.covered;
  counts.setup = raster_.counts();
  return counts;
}

void project_fragments(const View& view, const Fragments& fragments,
                       std::span<const uint32_t> order, PolygonList& out,
                       std::vector<uint32_t>* source) {
  const Camera& cam = view.camera;
  const glm::dmat4 mvp = view_projection(view);
  const auto planes = view_volume_planes();
  const bool perspective = cam.projection == Projection::kPerspective;
  std::vector<glm::dvec4> poly, next;
  std::vector<glm::dvec2> pixels;
  std::vector<float> depth;
  for (const uint32_t f : order) {
    poly.clear();
    for (const glm::dvec3& p : fragments.corners(f)) poly.push_back(mvp * glm::dvec4(p, 1.0));
    for (const glm::dvec4& plane : planes) {
      next.clear();
      for (size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec4 &a = poly[i], &b = poly[(i + 1) % poly.size()];
        const double da = glm::dot(plane, a), db = glm::dot(plane, b);
        if (da >= 0) next.push_back(a);
        // Cut from the inside corner towards the outside one, whatever the edge's direction.
        if (da >= 0 && db < 0) next.push_back(a + (b - a) * (da / (da - db)));
        if (da < 0 && db >= 0) next.push_back(b + (a - b) * (db / (db - da)));
      }
      poly.swap(next);
      if (poly.size() < 3) break;
    }
    if (poly.size() < 3) continue;
    pixels.clear();
    depth.clear();
    for (const glm::dvec4& c : poly) {
      pixels.emplace_back((c.x / c.w * 0.5 + 0.5) * view.width,
                          (0.5 - c.y / c.w * 0.5) * view.height);
      depth.push_back(
          float(perspective ? c.w : 0.5 * (c.z * (cam.far - cam.near) + (cam.far + cam.near))));
    }
    out.add(fragments.face[f], pixels, depth);
    if (source) source->push_back(f);
  }
}

}  // namespace vsd
