#include "core/visible_regions.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/clip2d.hpp"

namespace vsd {
namespace {

Rect bounds_of(std::span<const glm::dvec2> p) {
  Rect r{p[0], p[0]};
  for (const glm::dvec2& q : p) {
    r.min = glm::min(r.min, q);
    r.max = glm::max(r.max, q);
  }
  return r;
}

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

// One chunk of polygons' pieces, filled independently of the other chunks.
struct ChunkResult {
  PolygonList pieces;
  std::vector<int32_t> tags;
  std::vector<uint32_t> counts;
};

}  // namespace

VisibleRegions visible_regions(const PolygonList& polygons, std::span<const int32_t> tags) {
  const size_t n = polygons.size();
  if (tags.size() != n) {
    throw std::invalid_argument("visible_regions: one tag per polygon expected");
  }
  std::vector<Rect> boxes(n);
  std::vector<bool> used(n, false);  // has an interior: can show, and can hide
  for (size_t i = 0; i < n; ++i) {
    if (polygons[i].empty()) continue;
    boxes[i] = bounds_of(polygons[i]);
    used[i] = convex_orientation(polygons[i]) != 0;
  }
  const BoxGrid grid(boxes, used);

  VisibleRegions result;
  result.visible_area.assign(n, 0.0);
  constexpr size_t kChunk = 256;  // fixed, so the work split never depends on the thread count
  std::vector<ChunkResult> chunks((n + kChunk - 1) / kChunk);
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t k) {
    ChunkResult& chunk = chunks[k];
    PolygonList current, next;
    ClipScratch scratch;
    std::vector<uint32_t> later;
    for (size_t i = k * kChunk, end = std::min(n, i + kChunk); i < end; ++i) {
      current.clear();
      if (used[i]) {
        current.push_back(polygons[i]);
        grid.later(boxes[i], uint32_t(i), later);
        for (uint32_t j : later) {
          if (current.empty()) break;
          next.clear();
          for (size_t p = 0; p < current.size(); ++p) {
            if (apart(bounds_of(current[p]), boxes[j])) {
              next.push_back(current[p]);
            } else {
              convex_difference(current[p], polygons[j], next, scratch);
            }
          }
          std::swap(current, next);
        }
      }
      double area = 0;
      for (size_t p = 0; p < current.size(); ++p) {
        chunk.pieces.push_back(current[p]);
        chunk.tags.push_back(tags[i]);
        area += std::abs(signed_area(current[p]));
      }
      result.visible_area[i] = area;
      chunk.counts.push_back(static_cast<uint32_t>(current.size()));
    }
  });

  size_t points = 0, pieces = 0;
  for (const ChunkResult& chunk : chunks) {
    points += chunk.pieces.points.size();
    pieces += chunk.pieces.size();
  }
  result.pieces.points.reserve(points);
  result.pieces.offsets.reserve(pieces + 1);
  result.piece_tag.reserve(pieces);
  result.first_piece.reserve(n + 1);
  result.first_piece.push_back(0);
  for (const ChunkResult& chunk : chunks) {
    const uint32_t base = static_cast<uint32_t>(result.pieces.points.size());
    result.pieces.points.insert(result.pieces.points.end(), chunk.pieces.points.begin(),
                                chunk.pieces.points.end());
    for (size_t p = 1; p < chunk.pieces.offsets.size(); ++p) {
      result.pieces.offsets.push_back(base + chunk.pieces.offsets[p]);
    }
    result.piece_tag.insert(result.piece_tag.end(), chunk.tags.begin(), chunk.tags.end());
    for (uint32_t c : chunk.counts) result.first_piece.push_back(result.first_piece.back() + c);
  }
  return result;
}

}  // namespace vsd
