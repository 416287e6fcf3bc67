#include "core/overlap2d.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "core/predicates.hpp"

namespace vsd {
namespace {

bool closed_boxes_apart(const Rect& a, const Rect& b) {
  return a.max.x < b.min.x || b.max.x < a.min.x || a.max.y < b.min.y || b.max.y < a.min.y;
}

// Tests the lines through p's edges as separating axes against q's corners; p has winding `sp`
// (0: no area, then q may lie on either side of its line). Returns true when one separates them
// strictly; sets `touch` when one separates them only weakly (some corner of q on the line).
bool edge_separates(std::span<const glm::dvec2> p, int sp, std::span<const glm::dvec2> q,
                    bool& touch) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& u = p[i];
    const glm::dvec2& v = p[i + 1 == n ? 0 : i + 1];
    if (u == v) continue;
    int hi = -1, lo = 1;  // the largest and smallest orient2d(u, v, c) over q's corners
    for (const glm::dvec2& c : q) {
      const int o = orient2d(u, v, c);
      hi = std::max(hi, o);
      lo = std::min(lo, o);
      // A corner strictly on p's inner side (or, for p without area, corners on both sides):
      // this line separates nothing.
      if (sp > 0 ? hi > 0 : (sp < 0 ? lo < 0 : hi > 0 && lo < 0)) break;
    }
    if (sp > 0) {  // counter-clockwise: the outside is where orient2d < 0
      if (hi < 0) return true;
      touch |= hi == 0;
    } else if (sp < 0) {
      if (lo > 0) return true;
      touch |= lo == 0;
    } else if (hi < 0 || lo > 0) {
      return true;
    }
  }
  return false;
}

// A convex polygon whole (even without area, when triangulate_polygon would give nothing to test),
// a non-convex one as its triangles.
void convex_parts(std::span<const glm::dvec2> p, PolygonList2d& parts) {
  if (is_convex(p)) {
    parts.push_back(p);
    return;
  }
  std::vector<glm::uvec3> triangles;
  triangulate_polygon(p, triangles);
  for (const glm::uvec3& t : triangles) {
    const glm::dvec2 tri[3] = {p[t.x], p[t.y], p[t.z]};
    parts.push_back(tri);
  }
}

}  // namespace

Overlap convex_overlap(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
  if (a.empty() || b.empty()) return Overlap::kDisjoint;
  // The axes catch what the edges miss when both have no area (parallel segments end to end).
  if (closed_boxes_apart(bounds_of(a), bounds_of(b))) return Overlap::kDisjoint;
  const int sa = convex_orientation(a), sb = convex_orientation(b);
  bool touch = false;
  if (edge_separates(a, sa, b, touch) || edge_separates(b, sb, a, touch)) {
    return Overlap::kDisjoint;
  }
  // No edge separates them strictly, so the closed polygons meet; the interiors do too unless an
  // edge line separates them weakly or one has no interior.
  return touch || sa == 0 || sb == 0 ? Overlap::kTouching : Overlap::kOverlapping;
}

Overlap polygon_overlap(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b) {
  if (a.empty() || b.empty()) return Overlap::kDisjoint;
  if (closed_boxes_apart(bounds_of(a), bounds_of(b))) return Overlap::kDisjoint;
  if (is_convex(a) && is_convex(b)) return convex_overlap(a, b);
  PolygonList2d pa, pb;
  convex_parts(a, pa);
  convex_parts(b, pb);
  Overlap result = Overlap::kDisjoint;
  for (size_t i = 0; i < pa.size(); ++i) {
    for (size_t j = 0; j < pb.size(); ++j) {
      const Overlap o = convex_overlap(pa[i], pb[j]);
      if (o == Overlap::kOverlapping) return o;
      if (o == Overlap::kTouching) result = o;
    }
  }
  return result;
}

namespace {

// Whether the closed segment a-b meets the open rectangle: not when the segment lies on the
// far side of one of the rectangle's sides, nor when the whole rectangle lies on one closed side
// of the segment's line (the separating axes of a segment and a box).
bool meets_open_rect(const glm::dvec2& a, const glm::dvec2& b, const Rect& r) {
  if (std::max(a.x, b.x) <= r.min.x || std::min(a.x, b.x) >= r.max.x ||
      std::max(a.y, b.y) <= r.min.y || std::min(a.y, b.y) >= r.max.y) {
    return false;
  }
  if (a == b) return true;  // a point strictly inside
  const int o0 = orient2d(a, b, r.min), o1 = orient2d(a, b, {r.max.x, r.min.y});
  const int o2 = orient2d(a, b, r.max), o3 = orient2d(a, b, {r.min.x, r.max.y});
  const int hi = std::max({o0, o1, o2, o3}), lo = std::min({o0, o1, o2, o3});
  return hi > 0 && lo < 0;
}

}  // namespace

bool has_area(std::span<const glm::dvec2> p) {
  size_t k = 1;
  while (k < p.size() && p[k] == p[0]) ++k;
  for (size_t i = k + 1; i < p.size(); ++i) {
    if (orient2d(p[0], p[k], p[i]) != 0) return true;
  }
  return false;
}

RectRelation classify_rect(std::span<const glm::dvec2> polygon, const Rect& r) {
  if (!has_area(polygon)) return RectRelation::kDisjoint;
  return classify_rect_with_area(polygon, r);
}

RectRelation classify_rect_with_area(std::span<const glm::dvec2> polygon, const Rect& r) {
  bool contained = true, crosses = false;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[i + 1 == n ? 0 : i + 1];
    contained &= a.x >= r.min.x && a.x <= r.max.x && a.y >= r.min.y && a.y <= r.max.y;
    crosses = crosses || meets_open_rect(a, b, r);
  }
  // A boundary point inside the open rectangle has polygon interior next to it there.
  if (crosses) return contained ? RectRelation::kContained : RectRelation::kIntersecting;
  // Otherwise the open rectangle is all inside the polygon or all outside: one point decides.
  const glm::dvec2 mid(std::midpoint(r.min.x, r.max.x), std::midpoint(r.min.y, r.max.y));
  return point_in_polygon(mid, polygon) == Containment::kInside ? RectRelation::kSurrounding
                                                                : RectRelation::kDisjoint;
}

}  // namespace vsd
