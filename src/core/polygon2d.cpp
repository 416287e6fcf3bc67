#include "core/polygon2d.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <utility>

#include "core/predicates.hpp"

namespace vsd {

void PolygonList2d::push_back(std::span<const glm::dvec2> polygon) {
  points.insert(points.end(), polygon.begin(), polygon.end());
  offsets.push_back(static_cast<uint32_t>(points.size()));
}

void PolygonList2d::clear() {
  points.clear();
  offsets.assign(1, 0);
}

double signed_area(std::span<const glm::dvec2> p) {
  const size_t n = p.size();
  if (n < 3) return 0;
  // Relative to the first corner: far from the origin this keeps the products small.
  double twice = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const glm::dvec2 u = p[i] - p[0], v = p[i + 1] - p[0];
    twice += u.x * v.y - u.y * v.x;
  }
  return 0.5 * twice;
}

int convex_orientation(std::span<const glm::dvec2> p) {
  // The exact turn of the fan triangle that is largest in rounded arithmetic: any non-degenerate
  // one would do for an exactly convex polygon, but a polygon convex only up to rounding (a
  // clipped piece) can turn the wrong way by a hair where corners are nearly collinear.
  size_t best = 0;
  double largest = 0;
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const glm::dvec2 u = p[i] - p[0], v = p[i + 1] - p[0];
    if (const double a = std::abs(u.x * v.y - u.y * v.x); a > largest) largest = a, best = i;
  }
  if (best != 0) return orient2d(p[0], p[best], p[best + 1]);
  for (size_t i = 1; i + 1 < p.size(); ++i) {  // all rounded to 0: tiny, or truly no area
    if (const int o = orient2d(p[0], p[i], p[i + 1]); o != 0) return o;
  }
  return 0;
}

namespace {

int sign(double v) { return (v > 0) - (v < 0); }

// The corners with consecutive repeats (and a last corner repeating the first) dropped.
void distinct_corners(std::span<const glm::dvec2> p, std::vector<uint32_t>& ring) {
  ring.clear();
  for (uint32_t i = 0; i < p.size(); ++i) {
    if (ring.empty() || p[ring.back()] != p[i]) ring.push_back(i);
  }
  while (ring.size() > 1 && p[ring.back()] == p[ring.front()]) ring.pop_back();
}

bool is_convex_ring(std::span<const glm::dvec2> p, const std::vector<uint32_t>& ring) {
  const size_t m = ring.size();
  if (m < 3) return true;
  int turn = 0, first_dx = 0, last_dx = 0, dx_changes = 0;
  bool reverses = false;
  for (size_t i = 0; i < m; ++i) {
    const glm::dvec2& a = p[ring[i]];
    const glm::dvec2& b = p[ring[(i + 1) % m]];
    const glm::dvec2& c = p[ring[(i + 2) % m]];
    const int t = orient2d(a, b, c);
    if (t == 0) {
      // Collinear: a turn back when the two steps point opposite ways (exact: compare signs of
      // the coordinate differences, which rounding never changes).
      const int sx1 = sign(b.x - a.x), sx2 = sign(c.x - b.x);
      const int sy1 = sign(b.y - a.y), sy2 = sign(c.y - b.y);
      reverses |= sx1 * sx2 < 0 || sy1 * sy2 < 0;
    } else if (turn == 0) {
      turn = t;
    } else if (t != turn) {
      return false;
    }
    // A convex polygon's edges change x direction twice; one winding twice changes it 4 times.
    if (const int dx = sign(b.x - a.x); dx != 0) {
      if (first_dx == 0) first_dx = dx;
      if (last_dx != 0 && dx != last_dx) ++dx_changes;
      last_dx = dx;
    }
  }
  if (turn == 0) return true;  // no area
  if (last_dx != first_dx) ++dx_changes;
  return !reverses && dx_changes <= 2;
}

}  // namespace

bool is_convex(std::span<const glm::dvec2> polygon) {
  std::vector<uint32_t> ring;
  distinct_corners(polygon, ring);
  return is_convex_ring(polygon, ring);
}

Containment point_in_polygon(const glm::dvec2& p, std::span<const glm::dvec2> polygon) {
  int winding = 0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec2& a = polygon[i];
    const glm::dvec2& b = polygon[i + 1 == n ? 0 : i + 1];
    if ((a.y <= p.y) != (b.y <= p.y)) {
      // The edge crosses the horizontal through p (half-open at its upper end): count it when p
      // is on its left going up, or on its right going down.
      const int o = orient2d(a, b, p);
      if (o == 0) return Containment::kBoundary;
      if (b.y > a.y) {
        winding += o > 0;
      } else {
        winding -= o < 0;
      }
    } else if ((a.y == p.y || b.y == p.y) && p.x >= std::min(a.x, b.x) &&
               p.x <= std::max(a.x, b.x) && orient2d(a, b, p) == 0) {
      return Containment::kBoundary;  // on a horizontal edge, or a corner at p's height
    }
  }
  return winding != 0 ? Containment::kInside : Containment::kOutside;
}

bool segments_meet(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c,
                   const glm::dvec2& d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 > 0 || o3 * o4 > 0) return false;
  if (o1 != 0 || o2 != 0 || o3 != 0 || o4 != 0) return true;
  // All four collinear: they meet when their extents overlap on both axes.
  return std::max(std::min(a.x, b.x), std::min(c.x, d.x)) <=
             std::min(std::max(a.x, b.x), std::max(c.x, d.x)) &&
         std::max(std::min(a.y, b.y), std::min(c.y, d.y)) <=
             std::min(std::max(a.y, b.y), std::max(c.y, d.y));
}

namespace {

// The triangulation of a simple polygon in O(n log n): a plane sweep adds diagonals that cut it
// into y-monotone pieces, and each piece is triangulated in linear time.
//
// This work is based on: D. T. Lee and F. P. Preparata, "Location of a point in a planar
// subdivision and its applications", SIAM J. Computing 6(3):594-606, 1977 (the monotone
// decomposition by a sweep); M. R. Garey, D. S. Johnson, F. P. Preparata and R. E. Tarjan,
// "Triangulating a simple polygon", Information Processing Letters 7(4):175-179, 1978 (monotone
// pieces in linear time); as presented in M. de Berg, O. Cheong, M. van Kreveld and M. Overmars,
// "Computational Geometry: Algorithms and Applications", 3rd ed., 2008, chapter 3
// (MakeMonotone, TriangulateMonotonePolygon); and M. I. Shamos and D. Hoey, "Geometric
// intersection problems", FOCS 1976, whose test the same sweep runs to find a boundary crossing
// or touching itself.
//
// The corners, counter-clockwise, are swept from the top: higher y first, then lower x (as if the
// sweep line were turned by an infinitesimal angle, de Berg et al. section 3.2), coincident
// corners by index. The status is every edge the sweep line crosses, left to right, in a
// balanced tree (std::set). The sweep checks each pair of edges that become neighbours there;
// until it finds two that meet, no two edges cross above the sweep line, so the status order is
// a strict order and every comparison is consistent; when it finds them, it stops. A sweep that
// ends has therefore seen a simple polygon, for which de Berg et al. prove the pieces monotone.
class MonotoneSweep {
 public:
  // `q`: the corners, distinct consecutive ones, counter-clockwise.
  explicit MonotoneSweep(std::vector<glm::dvec2> q) : q_(std::move(q)), m_(uint32_t(q_.size())) {}
  MonotoneSweep(const MonotoneSweep&) = delete;  // the status's order points back here
  MonotoneSweep& operator=(const MonotoneSweep&) = delete;

  // Appends the m - 2 triangles (positions in q, counter-clockwise); false, appending nothing,
  // when the boundary crosses or touches itself.
  bool triangulate(std::vector<glm::uvec3>& out) {
    if (!sweep()) return false;
    pieces(out);
    return true;
  }

 private:
  enum class Kind : uint8_t { kStart, kEnd, kSplit, kMerge, kLeft, kRight };

  // Edge e runs from corner e to corner e + 1.
  uint32_t next(uint32_t k) const { return k + 1 == m_ ? 0 : k + 1; }
  uint32_t prev(uint32_t k) const { return k == 0 ? m_ - 1 : k - 1; }
  uint32_t upper(uint32_t e) const { return rank_[e] < rank_[next(e)] ? e : next(e); }
  uint32_t lower(uint32_t e) const { return rank_[e] < rank_[next(e)] ? next(e) : e; }
  // Going down, an edge has the interior on its right: it bounds a region of the sweep on the
  // left and has a helper.
  bool down(uint32_t e) const { return rank_[e] < rank_[next(e)]; }

  // The status order: edge a left of edge b, compared where the later of their upper ends lies.
  // A tie there means they touch: it is flagged, and the sweep stops.
  struct At {
    uint32_t corner;
  };
  struct Order {
    using is_transparent = void;
    MonotoneSweep* s;
    bool operator()(uint32_t a, uint32_t b) const {
      if (s->rank_[s->upper(a)] <= s->rank_[s->upper(b)]) return s->side_of_edge(a, b) > 0;
      return s->side_of_edge(b, a) < 0;
    }
    bool operator()(uint32_t e, At v) const { return s->side(e, v.corner) > 0; }
    bool operator()(At v, uint32_t e) const { return s->side(e, v.corner) < 0; }
  };
  using Status = std::set<uint32_t, Order>;

  // Which side of edge e corner v lies on (+1 right, in x, -1 left); 0 flags a touch.
  int side(uint32_t e, uint32_t v) {
    const int o = orient2d(q_[upper(e)], q_[lower(e)], q_[v]);
    touch_ |= o == 0;
    return o;
  }
  // Which side of edge e edge f lies on, f starting no higher than e: by f's upper end, or by its
  // lower end when both start at one corner.
  int side_of_edge(uint32_t e, uint32_t f) {
    const uint32_t u = upper(f);
    if (u == upper(e)) {
      const int o = orient2d(q_[u], q_[lower(e)], q_[lower(f)]);
      touch_ |= o == 0;
      return o;
    }
    return side(e, u);
  }

  // Whether two edges meet anywhere but at the corner they share (Shamos and Hoey's test).
  bool meet(uint32_t e, uint32_t f) const {
    if (next(e) == f || next(f) == e) {
      // Consecutive: they overlap only by doubling back along one line.
      const uint32_t c = next(e) == f ? f : e, a = prev(c), b = next(c);
      const glm::dvec2 u = q_[a] - q_[c], w = q_[b] - q_[c];
      return orient2d(q_[a], q_[c], q_[b]) == 0 && sign(u.x) == sign(w.x) && sign(u.y) == sign(w.y);
    }
    return segments_meet(q_[e], q_[next(e)], q_[f], q_[next(f)]);
  }

  bool insert(uint32_t e) {
    const auto [it, fresh] = status_.insert(e);
    where_[e] = it;
    if (touch_) return false;
    if (it != status_.begin() && meet(*std::prev(it), e)) return false;
    return std::next(it) == status_.end() || !meet(e, *std::next(it));
  }

  bool erase(uint32_t e) {
    const auto it = status_.erase(where_[e]);
    return it == status_.begin() || it == status_.end() || !meet(*std::prev(it), *it);
  }

  // The edge directly left of corner v (whose own edges are not in the status), which must bound
  // the interior on the left; m_ when there is none.
  uint32_t left_of(uint32_t v) {
    const auto it = status_.lower_bound(At{v});
    if (touch_ || it == status_.begin() || !down(*std::prev(it))) return m_;
    return *std::prev(it);
  }

  // Adds the diagonal between nodes a and b (corners of one piece), which splits it in two: a
  // keeps its incoming edge, b its outgoing one, and their new copies the rest. Returns a's copy.
  uint32_t connect(uint32_t a, uint32_t b) {
    const auto a2 = uint32_t(corner_.size()), b2 = a2 + 1;
    const uint32_t an = next_[a], bp = prev_[b];
    corner_.push_back(corner_[a]);
    corner_.push_back(corner_[b]);
    next_.resize(a2 + 2);
    prev_.resize(a2 + 2);
    next_[a] = b, prev_[b] = a;
    next_[a2] = an, prev_[an] = a2;
    next_[b2] = a2, prev_[a2] = b2;
    next_[bp] = b2, prev_[b2] = bp;
    return a2;
  }
  // The diagonal up to the helper of edge e when that is a merge corner; the node of v that
  // then faces down is its copy (`keep_incoming` false) or v itself.
  uint32_t connect_merge_helper(uint32_t v, uint32_t e, bool keep_incoming) {
    const uint32_t h = helper_[e];
    if (kind_[corner_[h]] != Kind::kMerge) return v;
    const uint32_t copy = connect(v, h);
    return keep_incoming ? v : copy;
  }

  Kind kind(uint32_t v) const {
    const bool p_above = rank_[prev(v)] < rank_[v], n_above = rank_[next(v)] < rank_[v];
    if (p_above != n_above) return p_above ? Kind::kLeft : Kind::kRight;
    const int turn = orient2d(q_[prev(v)], q_[v], q_[next(v)]);  // 0: a spike, caught later
    if (p_above) return turn > 0 ? Kind::kEnd : Kind::kMerge;
    return turn > 0 ? Kind::kStart : Kind::kSplit;
  }

  // MakeMonotone (de Berg et al., section 3.2), with every edge in the status for the test of
  // crossings. Corner v's incoming edge is prev(v), its outgoing edge v.
  bool sweep() {
    std::vector<uint32_t> order(m_);
    for (uint32_t k = 0; k < m_; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      const glm::dvec2 &p = q_[a], &r = q_[b];
      return p.y > r.y || (p.y == r.y && (p.x < r.x || (p.x == r.x && a < b)));
    });
    rank_.resize(m_);
    for (uint32_t i = 0; i < m_; ++i) rank_[order[i]] = i;
    // Two corners at one point touch, though the edges there may never be in the status
    // together (those of one end where those of the other start).
    for (uint32_t i = 1; i < m_; ++i) {
      if (q_[order[i - 1]] == q_[order[i]]) return false;
    }
    kind_.resize(m_);
    for (uint32_t k = 0; k < m_; ++k) kind_[k] = kind(k);
    corner_.resize(m_);
    next_.resize(m_);
    prev_.resize(m_);
    for (uint32_t k = 0; k < m_; ++k) corner_[k] = k, next_[k] = next(k), prev_[k] = prev(k);
    helper_.assign(m_, 0);
    where_.assign(m_, status_.end());
    for (const uint32_t v : order) {
      const uint32_t in = prev(v), out = v;
      switch (kind_[v]) {
        case Kind::kStart:
          helper_[out] = v;
          if (!insert(out) || !insert(in)) return false;
          break;
        case Kind::kEnd:
          connect_merge_helper(v, in, true);
          if (!erase(in) || !erase(out)) return false;
          break;
        case Kind::kSplit: {
          const uint32_t e = left_of(v);
          if (e == m_) return false;
          helper_[out] = connect(v, helper_[e]);  // the copy faces the right-hand region
          helper_[e] = v;
          if (!insert(out) || !insert(in)) return false;
          break;
        }
        case Kind::kMerge: {
          const uint32_t node = connect_merge_helper(v, in, false);
          if (!erase(in) || !erase(out)) return false;
          const uint32_t e = left_of(v);
          if (e == m_) return false;
          helper_[e] = connect_merge_helper(node, e, true);
          break;
        }
        case Kind::kLeft:
          helper_[out] = connect_merge_helper(v, in, false);
          if (!erase(in) || !insert(out)) return false;
          break;
        case Kind::kRight: {
          if (!erase(out)) return false;
          const uint32_t e = left_of(v);
          if (e == m_) return false;
          helper_[e] = connect_merge_helper(v, e, true);
          if (!insert(in)) return false;
          break;
        }
      }
    }
    return true;
  }

  // Each piece (a cycle of nodes) triangulated by TriangulateMonotonePolygon (de Berg et al.,
  // section 3.3): corners merged top to bottom from its two chains, a stack of the corners still
  // waiting for a triangle.
  void pieces(std::vector<glm::uvec3>& out) const {
    std::vector<bool> seen(corner_.size(), false);
    std::vector<uint32_t> piece;
    std::vector<std::pair<uint32_t, bool>> sorted, stack;  // corner, on the left chain
    for (uint32_t start = 0; start < corner_.size(); ++start) {
      if (seen[start]) continue;
      piece.clear();
      for (uint32_t n = start; !seen[n]; n = next_[n]) seen[n] = true, piece.push_back(corner_[n]);
      const size_t k = piece.size();
      size_t top = 0, bottom = 0;
      for (size_t i = 1; i < k; ++i) {
        if (rank_[piece[i]] < rank_[piece[top]]) top = i;
        if (rank_[piece[i]] > rank_[piece[bottom]]) bottom = i;
      }
      // Counter-clockwise from the top runs the left chain down, clockwise the right chain.
      sorted.assign(1, {piece[top], true});
      for (size_t l = (top + 1) % k, r = (top + k - 1) % k; l != bottom || r != bottom;) {
        if (r == bottom || (l != bottom && rank_[piece[l]] < rank_[piece[r]])) {
          sorted.emplace_back(piece[l], true), l = (l + 1) % k;
        } else {
          sorted.emplace_back(piece[r], false), r = (r + k - 1) % k;
        }
      }
      sorted.emplace_back(piece[bottom], false);
      // Against the chain on the stack, the corner u: triangles with each pair on the stack.
      const auto fan_stack = [&](uint32_t u, bool left) {
        for (size_t i = 1; i < stack.size(); ++i) {
          const uint32_t high = stack[i - 1].first, low = stack[i].first;
          out.push_back(left ? glm::uvec3(u, low, high) : glm::uvec3(u, high, low));
        }
      };
      stack.assign(sorted.begin(), sorted.begin() + 2);
      for (size_t j = 2; j + 1 < k; ++j) {
        const auto [u, left] = sorted[j];
        if (left != stack.back().second) {
          fan_stack(u, left);
          stack.assign({sorted[j - 1], sorted[j]});
          continue;
        }
        // Same chain: cut off the corners the stack keeps while the diagonal is inside.
        auto last = stack.back();
        stack.pop_back();
        while (!stack.empty()) {
          const uint32_t s = stack.back().first;
          const glm::uvec3 t = left ? glm::uvec3(s, last.first, u) : glm::uvec3(u, last.first, s);
          if (orient2d(q_[t.x], q_[t.y], q_[t.z]) <= 0) break;
          out.push_back(t);
          last = stack.back();
          stack.pop_back();
        }
        stack.push_back(last);
        stack.push_back(sorted[j]);
      }
      fan_stack(sorted[k - 1].first, !stack.back().second);
    }
  }

  std::vector<glm::dvec2> q_;
  uint32_t m_;
  std::vector<uint32_t> rank_;                  // place in the sweep, per corner
  std::vector<Kind> kind_;                      // per corner
  std::vector<uint32_t> corner_, next_, prev_;  // per node: the pieces' cycles
  std::vector<uint32_t> helper_;                // per edge going down: a node
  Status status_{Order{this}};
  std::vector<Status::iterator> where_;  // per edge in the status
  bool touch_ = false;
};

}  // namespace

void triangulate_polygon(std::span<const glm::dvec2> polygon, std::vector<glm::uvec3>& out) {
  std::vector<uint32_t> ring;
  distinct_corners(polygon, ring);
  const size_t m = ring.size();
  auto fan = [&] {
    for (size_t k = 1; k + 1 < m; ++k) out.emplace_back(ring[0], ring[k], ring[k + 1]);
  };
  if (m < 3) return;
  if (is_convex_ring(polygon, ring)) {
    fan();
    return;
  }
  // The winding is the turn at the lowest-leftmost corner, a corner of the convex hull (0 only
  // where the boundary doubles back there, which is not simple).
  size_t lo = 0;
  for (size_t i = 1; i < m; ++i) {
    const glm::dvec2 &q = polygon[ring[i]], &r = polygon[ring[lo]];
    if (q.y < r.y || (q.y == r.y && q.x < r.x)) lo = i;
  }
  const int s =
      orient2d(polygon[ring[(lo + m - 1) % m]], polygon[ring[lo]], polygon[ring[(lo + 1) % m]]);
  if (s == 0) {
    fan();
    return;
  }
  // The sweep works counter-clockwise: a clockwise polygon is swept reversed, and its triangles
  // turned back.
  if (s < 0) std::reverse(ring.begin(), ring.end());
  std::vector<glm::dvec2> q(m);
  for (size_t k = 0; k < m; ++k) q[k] = polygon[ring[k]];
  std::vector<glm::uvec3> triangles;
  triangles.reserve(m - 2);
  if (!MonotoneSweep(std::move(q)).triangulate(triangles)) {
    if (s < 0) std::reverse(ring.begin(), ring.end());
    fan();
    return;
  }
  for (const glm::uvec3& t : triangles) {
    out.push_back(s > 0 ? glm::uvec3(ring[t.x], ring[t.y], ring[t.z])
                        : glm::uvec3(ring[t.x], ring[t.z], ring[t.y]));
  }
}

Rect bounds_of(std::span<const glm::dvec2> p) {
  Rect r{p[0], p[0]};
  for (const glm::dvec2& q : p) {
    r.min = glm::min(r.min, q);
    r.max = glm::max(r.max, q);
  }
  return r;
}

}  // namespace vsd
