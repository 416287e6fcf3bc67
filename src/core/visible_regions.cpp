#include "core/visible_regions.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/clip2d.hpp"
#include "core/polygon2d.hpp"

namespace vsd {
namespace {

// Boxes whose interiors are apart: polygons inside them cannot overlap.
bool apart(const Rect& a, const Rect& b) {
  return a.max.x <= b.min.x || b.max.x <= a.min.x || a.max.y <= b.min.y || b.max.y <= a.min.y;
}

// A uniform grid over the polygons' bounding boxes; every cell lists, in increasing order of
// polygon, the polygons whose boxes meet it, with their boxes (so that the box test in a query
// reads the cell's memory, not the whole list's).
class BoxGrid {
 public:
  BoxGrid(const std::vector<Rect>& boxes, const std::vector<bool>& used) {
    Rect all{glm::dvec2(INFINITY), glm::dvec2(-INFINITY)};
    double extent = 0;
    size_t count = 0;
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (!used[i]) continue;
      all.min = glm::min(all.min, boxes[i].min);
      all.max = glm::max(all.max, boxes[i].max);
      extent += std::max(boxes[i].max.x - boxes[i].min.x, boxes[i].max.y - boxes[i].min.y);
      ++count;
    }
    if (count == 0) return;
    origin_ = all.min;
    // Cells about the size of a typical polygon, but no more than about 4 per polygon.
    const glm::dvec2 size = all.max - all.min;
    double cell = extent / static_cast<double>(count);
    cell = std::max(cell, std::sqrt(size.x * size.y / (4.0 * static_cast<double>(count))));
    cell = std::max({cell, size.x / 4096, size.y / 4096});
    inv_cell_ = 1.0 / cell;
    nx_ = std::max(1, static_cast<int>(std::ceil(size.x * inv_cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(size.y * inv_cell_)));
    start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (used[i]) visit(cells_of(boxes[i]), [&](size_t c) { ++start_[c + 1]; });
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    entries_.resize(start_.back());
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < boxes.size(); ++i) {
      if (!used[i]) continue;
      visit(cells_of(boxes[i]), [&](size_t c) { entries_[fill[c]++] = {boxes[i], uint32_t(i)}; });
    }
  }

  // The polygons after `i` whose boxes overlap `box` (interiors, not just borders), sorted.
  // Each is reported from one cell only: the first the two boxes share.
  void later(const Rect& box, uint32_t i, std::vector<uint32_t>& out) const {
    out.clear();
    if (nx_ == 0) return;
    const CellRange mine = cells_of(box);
    for (int y = mine.y0; y <= mine.y1; ++y) {
      for (int x = mine.x0; x <= mine.x1; ++x) {
        const size_t c = static_cast<size_t>(y) * nx_ + x;
        const Entry* begin = entries_.data() + start_[c];
        const Entry* end = entries_.data() + start_[c + 1];
        begin =
            std::upper_bound(begin, end, i, [](uint32_t v, const Entry& e) { return v < e.index; });
        for (const Entry* e = begin; e != end; ++e) {
          if (apart(box, e->box)) continue;
          const CellRange theirs = cells_of(e->box);
          if (std::max(mine.x0, theirs.x0) == x && std::max(mine.y0, theirs.y0) == y) {
            out.push_back(e->index);
          }
        }
      }
    }
    std::sort(out.begin(), out.end());
  }

 private:
  struct Entry {
    Rect box;
    uint32_t index;
  };
  struct CellRange {
    int x0, y0, x1, y1;
  };

  int cell_of(double v, double origin, int n) const {
    const int c = static_cast<int>((v - origin) * inv_cell_);
    return std::clamp(c, 0, n - 1);
  }

  CellRange cells_of(const Rect& box) const {
    return {cell_of(box.min.x, origin_.x, nx_), cell_of(box.min.y, origin_.y, ny_),
            cell_of(box.max.x, origin_.x, nx_), cell_of(box.max.y, origin_.y, ny_)};
  }

  template <class F>
  void visit(const CellRange& r, F&& f) const {
    for (int y = r.y0; y <= r.y1; ++y) {
      for (int x = r.x0; x <= r.x1; ++x) f(static_cast<size_t>(y) * nx_ + x);
    }
  }

  glm::dvec2 origin_{0.0};
  double inv_cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> start_;
  std::vector<Entry> entries_;
};

// One chunk of convex parts' pieces, filled independently of the other chunks.
struct ChunkResult {
  PolygonList2d pieces;
  std::vector<uint32_t> counts;  // per part
  std::vector<double> areas;     // per part
};

void check_list(std::span<const glm::dvec2> points, std::span<const uint32_t> offsets,
                std::span<const int32_t> tags) {
  if (offsets.size() != tags.size() + 1 || offsets[0] != 0 || offsets.back() > points.size()) {
    throw std::invalid_argument("visible_regions: offsets must run from 0, one tag per polygon");
  }
  for (size_t i = 1; i < offsets.size(); ++i) {
    if (offsets[i] < offsets[i - 1]) {
      throw std::invalid_argument("visible_regions: offsets must not decrease");
    }
  }
}

}  // namespace

VisibleRegions visible_regions(std::span<const glm::dvec2> points,
                               std::span<const uint32_t> offsets, std::span<const int32_t> tags) {
  check_list(points, offsets, tags);
  const size_t n = tags.size();
  // The painter's list as convex parts in the same order: a non-convex polygon becomes its
  // triangles, which only touch one another, so they never cut each other.
  PolygonList2d parts;
  std::vector<uint32_t> source;
  std::vector<glm::uvec3> triangles;
  for (size_t i = 0; i < n; ++i) {
    const std::span<const glm::dvec2> p = points.subspan(offsets[i], offsets[i + 1] - offsets[i]);
    if (is_convex(p)) {
      parts.push_back(p);
      source.push_back(static_cast<uint32_t>(i));
      continue;
    }
    triangles.clear();
    triangulate_polygon(p, triangles);
    for (const glm::uvec3& t : triangles) {
      const glm::dvec2 tri[3] = {p[t.x], p[t.y], p[t.z]};
      parts.push_back(tri);
      source.push_back(static_cast<uint32_t>(i));
    }
  }
  const size_t m = parts.size();
  std::vector<Rect> boxes(m);
  std::vector<bool> used(m, false);  // has an interior: can show, and can hide
  for (size_t i = 0; i < m; ++i) {
    if (parts[i].empty()) continue;
    boxes[i] = bounds_of(parts[i]);
    used[i] = convex_orientation(parts[i]) != 0;
  }
  const BoxGrid grid(boxes, used);

  constexpr size_t kChunk = 256;  // fixed, so the work split never depends on the thread count
  std::vector<ChunkResult> chunks((m + kChunk - 1) / kChunk);
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t k) {
    ChunkResult& chunk = chunks[k];
    PolygonList2d current, next;
    ClipScratch scratch;
    std::vector<uint32_t> later;
    for (size_t i = k * kChunk, end = std::min(m, i + kChunk); i < end; ++i) {
      current.clear();
      if (used[i]) {
        current.push_back(parts[i]);
        grid.later(boxes[i], uint32_t(i), later);
        for (uint32_t j : later) {
          if (current.empty()) break;
          next.clear();
          for (size_t p = 0; p < current.size(); ++p) {
            if (apart(bounds_of(current[p]), boxes[j])) {
              next.push_back(current[p]);
            } else {
              convex_difference(current[p], parts[j], next, scratch);
            }
          }
          std::swap(current, next);
        }
      }
      double area = 0;
      for (size_t p = 0; p < current.size(); ++p) {
        chunk.pieces.push_back(current[p]);
        area += std::abs(signed_area(current[p]));
      }
      chunk.counts.push_back(static_cast<uint32_t>(current.size()));
      chunk.areas.push_back(area);
    }
  });

  // Gather in part order, which is polygon order.
  VisibleRegions result;
  size_t total_points = 0, total_pieces = 0;
  for (const ChunkResult& chunk : chunks) {
    total_points += chunk.pieces.points.size();
    total_pieces += chunk.pieces.size();
  }
  result.pieces.points.reserve(total_points);
  result.pieces.offsets.reserve(total_pieces + 1);
  result.piece_tag.reserve(total_pieces);
  result.first_piece.assign(n + 1, 0);
  result.visible_area.assign(n, 0.0);
  size_t part = 0;
  for (const ChunkResult& chunk : chunks) {
    const uint32_t base = static_cast<uint32_t>(result.pieces.points.size());
    result.pieces.points.insert(result.pieces.points.end(), chunk.pieces.points.begin(),
                                chunk.pieces.points.end());
    for (size_t p = 1; p < chunk.pieces.offsets.size(); ++p) {
      result.pieces.offsets.push_back(base + chunk.pieces.offsets[p]);
    }
    for (size_t c = 0; c < chunk.counts.size(); ++c, ++part) {
      const uint32_t i = source[part];
      result.piece_tag.insert(result.piece_tag.end(), chunk.counts[c], tags[i]);
      result.first_piece[i + 1] += chunk.counts[c];
      result.visible_area[i] += chunk.areas[c];
    }
  }
  for (size_t i = 0; i < n; ++i) result.first_piece[i + 1] += result.first_piece[i];
  return result;
}

}  // namespace vsd
