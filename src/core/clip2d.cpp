#include "core/clip2d.hpp"

#include <algorithm>
#include <cmath>

#include "core/overlap2d.hpp"
#include "core/predicates.hpp"

namespace vsd {
namespace {

// The rounded value of orient2d's determinant: only for placing new corners, never for a side.
double cross(const HalfPlane& h, const glm::dvec2& p) {
  return (h.b.x - h.a.x) * (p.y - h.a.y) - (h.b.y - h.a.y) * (p.x - h.a.x);
}

// The corner where the edge from `in` (strictly inside) to `out` (strictly outside) meets the
// line. The exact signs guarantee 0 < t < 1 for the true values; the rounded ones are clamped.
glm::dvec2 crossing(const HalfPlane& h, const glm::dvec2& in, const glm::dvec2& out) {
  const double din = cross(h, in), dout = cross(h, out);
  double t = din / (din - dout);
  if (!(t >= 0)) t = 0;  // also when both rounded to 0 (NaN)
  if (t > 1) t = 1;
  return in + (out - in) * t;
}

// Sutherland-Hodgman against h, writing either side (or both) of the cut. An output stays empty
// unless some corner is strictly on its side.
void cut(std::span<const glm::dvec2> poly, const HalfPlane& h, std::vector<glm::dvec2>* inside,
         std::vector<glm::dvec2>* outside) {
  if (inside) inside->clear();
  if (outside) outside->clear();
  const size_t n = poly.size();
  if (n == 0) return;
  bool any_in = false, any_out = false;
  const int s0 = orient2d(h.a, h.b, poly[0]);
  int si = s0;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = i + 1 == n ? 0 : i + 1;
    const int sj = j == 0 ? s0 : orient2d(h.a, h.b, poly[j]);
    any_in |= si > 0;
    any_out |= si < 0;
    if (si >= 0 && inside) inside->push_back(poly[i]);
    if (si <= 0 && outside) outside->push_back(poly[i]);
    if (si * sj < 0) {
      const glm::dvec2 q = si > 0 ? crossing(h, poly[i], poly[j]) : crossing(h, poly[j], poly[i]);
      if (inside) inside->push_back(q);
      if (outside) outside->push_back(q);
    }
    si = sj;
  }
  if (inside && !any_in) inside->clear();
  if (outside && !any_out) outside->clear();
}

// Keeps the points whose coordinate `axis` is >= bound (keep_above) or <= bound; new corners get
// exactly `bound` in that coordinate.
void clip_axis(std::span<const glm::dvec2> poly, int axis, double bound, bool keep_above,
               std::vector<glm::dvec2>& out) {
  out.clear();
  const size_t n = poly.size();
  auto side = [&](const glm::dvec2& p) {
    const double v = p[axis];
    return v == bound ? 0 : ((v > bound) == keep_above ? 1 : -1);
  };
  bool any_in = false;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& p = poly[i];
    const glm::dvec2& q = poly[i + 1 == n ? 0 : i + 1];
    const int sp = side(p), sq = side(q);
    any_in |= sp > 0;
    if (sp >= 0) out.push_back(p);
    if (sp * sq < 0) {
      const glm::dvec2& in = sp > 0 ? p : q;
      const glm::dvec2& outside = sp > 0 ? q : p;
      const double t = (bound - in[axis]) / (outside[axis] - in[axis]);  // in (0, 1)
      glm::dvec2 c;
      c[axis] = bound;
      c[1 - axis] = in[1 - axis] + (outside[1 - axis] - in[1 - axis]) * t;
      out.push_back(c);
    }
  }
  if (!any_in) out.clear();
}

}  // namespace

void clip_convex(std::span<const glm::dvec2> poly, const HalfPlane& h,
                 std::vector<glm::dvec2>& out) {
  cut(poly, h, &out, nullptr);
}

void split_convex(std::span<const glm::dvec2> poly, const HalfPlane& h,
                  std::vector<glm::dvec2>& inside, std::vector<glm::dvec2>& outside) {
  cut(poly, h, &inside, &outside);
}

namespace {

// The largest absolute coordinate.
double magnitude(std::span<const glm::dvec2> p) {
  double m = 0;
  for (const glm::dvec2& q : p) m = std::max({m, std::abs(q.x), std::abs(q.y)});
  return m;
}

// Whether the polygon's mean width, 2 area / perimeter, is at most `width` (so a polygon shrunk
// to a point is).
bool thinner_than(std::span<const glm::dvec2> p, double width) {
  double perimeter = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) perimeter += glm::length(p[(i + 1) % n] - p[i]);
  return 2 * std::abs(signed_area(p)) <= width * perimeter;
}

// b's edges as the half-planes whose intersection is b, whatever b's winding (s = its sign).
HalfPlane inner_side(const glm::dvec2& u, const glm::dvec2& v, int s) {
  return s > 0 ? HalfPlane{u, v} : HalfPlane{v, u};
}

}  // namespace

void intersect_convex(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                      std::vector<glm::dvec2>& out) {
  out.clear();
  if (convex_overlap(a, b) != Overlap::kOverlapping) return;
  const int sb = convex_orientation(b);
  std::vector<glm::dvec2> rest(a.begin(), a.end());
  for (size_t i = 0, n = b.size(); i < n && !rest.empty(); ++i) {
    const glm::dvec2& u = b[i];
    const glm::dvec2& v = b[i + 1 == n ? 0 : i + 1];
    if (u == v) continue;
    clip_convex(rest, inner_side(u, v, sb), out);
    rest.swap(out);
  }
  out.swap(rest);
}

void clip_to_rect(std::span<const glm::dvec2> poly, const Rect& r, std::vector<glm::dvec2>& out) {
  std::vector<glm::dvec2> tmp;
  clip_axis(poly, 0, r.min.x, true, out);
  clip_axis(out, 0, r.max.x, false, tmp);
  clip_axis(tmp, 1, r.min.y, true, out);
  clip_axis(out, 1, r.max.y, false, tmp);
  out.swap(tmp);
}

void convex_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                       PolygonList2d& out, ClipScratch& scratch) {
  if (convex_overlap(a, b) != Overlap::kOverlapping) {
    out.push_back(a);
    return;
  }
  const int sb = convex_orientation(b);  // not 0: b has an interior
  const double noise = kSliverWidth * std::max(magnitude(a), magnitude(b));
  scratch.rest.assign(a.begin(), a.end());
  for (size_t i = 0, n = b.size(); i < n && !scratch.rest.empty(); ++i) {
    const glm::dvec2& u = b[i];
    const glm::dvec2& v = b[i + 1 == n ? 0 : i + 1];
    if (u == v) continue;
    split_convex(scratch.rest, inner_side(u, v, sb), scratch.inside, scratch.outside);
    if (!scratch.outside.empty() && !thinner_than(scratch.outside, noise)) {
      out.push_back(scratch.outside);
    }
    scratch.rest.swap(scratch.inside);
  }
}

void convex_difference(std::span<const glm::dvec2> a, std::span<const glm::dvec2> b,
                       PolygonList2d& out) {
  ClipScratch scratch;
  convex_difference(a, b, out, scratch);
}

}  // namespace vsd
