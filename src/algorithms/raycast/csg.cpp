// CSG in the ray caster (Roth 1982): see csg.hpp.
#include "algorithms/raycast/csg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "algorithms/raycast/traverse.hpp"
#include "core/finite.hpp"
#include "core/flat_scene.hpp"
#include "core/triangle_scene.hpp"

namespace vsd::raycast {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Op = CsgNode::Op;

// The world box of the leaf-space box [lo, hi] under m.
bvh::Box world_box(const glm::dmat4& m, const glm::dvec3& lo, const glm::dvec3& hi) {
  bvh::Box b;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    b.grow(glm::vec3(m * glm::dvec4(corner, 1.0)));
  }
  return b;
}

// Widens the box by a few float ulps of its coordinates, which rounding its corners to float may
// have taken off.
void pad(bvh::Box& b) {
  const glm::vec3 m = glm::max(glm::abs(b.lo), glm::abs(b.hi));
  const float e = 8 * std::numeric_limits<float>::epsilon() * std::max({m.x, m.y, m.z});
  b.lo -= e;
  b.hi += e;
}

bvh::Box intersection(const bvh::Box& a, const bvh::Box& b) {
  bvh::Box r;
  r.lo = glm::max(a.lo, b.lo);
  r.hi = glm::min(a.hi, b.hi);
  if (r.lo.x > r.hi.x || r.lo.y > r.hi.y || r.lo.z > r.hi.z) return bvh::Box{};
  return r;
}

// The ray's whole line (tnear = -inf), unculled: what leaf intervals are computed on.
Ray whole_line(const Ray& ray) {
  Ray line = ray;
  line.tnear = -std::numeric_limits<float>::infinity();
  line.keep_sign = 0;
  return line;
}

// Whether the line meets the box anywhere: the traversal's robust slab test.
bool meets(const Ray& line, const bvh::Box& b) {
  const float box[6] = {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z};
  float enter;
  return !b.empty() && hit_box(box, line, std::numeric_limits<float>::infinity(), enter);
}

bool is_leaf(Op op) { return op >= Op::kSphere; }

bool inside(Op op, bool a, bool b) {
  switch (op) {
    case Op::kUnion:
      return a || b;
    case Op::kIntersection:
      return a && b;
    default:  // kDifference
      return a && !b;
  }
}

// The result of `op` on two interval lists: one sweep over both lists' bounds in t order. Bounds
// of both at the same t are taken together, and the result gets a bound only where its inside
// changes: from the left operand's bound if it has one there, else from the right's, whose
// surfaces a difference turns inside out (kFlip).
void combine(Op op, const std::vector<CsgBound>& a, const std::vector<CsgBound>& b,
             std::vector<CsgBound>& out) {
  out.clear();
  if (a.empty() || b.empty()) {
    if (op == Op::kUnion) {
      out = a.empty() ? b : a;
    } else if (op == Op::kDifference) {
      out = a;
    }
    return;
  }
  const uint32_t flip = op == Op::kDifference ? kFlip : 0;
  size_t i = 0, j = 0;
  bool in = false;
  while (i < a.size() || j < b.size()) {
    const double t = std::min(i < a.size() ? a[i].t : kInf, j < b.size() ? b[j].t : kInf);
    const bool at_a = i < a.size() && a[i].t == t, at_b = j < b.size() && b[j].t == t;
    const uint32_t sub = at_a ? a[i].sub : b[j].sub ^ flip;
    i += at_a;
    j += at_b;
    // A list is inside after an odd number of its bounds.
    const bool now = inside(op, i % 2 == 1, j % 2 == 1);
    if (now != in) {
      out.push_back({t, sub});
      in = now;
    }
  }
}

// A crossing of a line with a mesh triangle: +1 entering the solid, -1 leaving it.
struct Crossing {
  double t;
  uint32_t sub;
  int step;
};

// Every crossing of `line` (tnear = -inf) with the mesh's triangles (`hits`: scratch). A crossing
// enters where the triangle faces the ray (the watertight test's determinant has the front sign;
// mirrored: the other sign).
void collect_crossings(const Ray& line, const bvh::WideBvh& wide, const std::vector<Prim>& prims,
                       uint32_t surface, bool mirrored, std::vector<Hit>& hits,
                       std::vector<Crossing>& out) {
  if (wide.nodes.empty()) return;
  hits.clear();
  RayCounts counts;
  traverse_all({nullptr, wide.nodes.data(), prims.data(), nullptr}, line,
               std::numeric_limits<float>::infinity(), hits, counts);
  Ray front = line;
  front.keep_sign = kFrontSign;
  for (const Hit& h : hits) {
    Hit facing;
    const bool front_face = intersect_triangle(front, prims[h.prim], h.prim, facing);
    out.push_back({double(h.t), surface + h.prim, front_face != mirrored ? 1 : -1});
  }
}

}  // namespace

struct CsgSolids::Scratch {
  std::vector<std::vector<CsgBound>> lists;  // per part of the solid being tested
  std::vector<uint8_t> live;                 // per part: its box meets the line
  std::vector<Crossing> crossings;
  std::vector<Hit> hits;
};

CsgSolids::Scratch& CsgSolids::scratch() {
  thread_local Scratch s;
  return s;
}

void CsgSolids::clear() {
  parts_.clear();
  leaves_.clear();
  meshes_.clear();
  solids_.clear();
}

bool CsgSolids::add(const Scene& scene, const Object& object, int32_t first_face,
                    const RaySpace& space, bvh::Box& box, bool& skipped) {
  skipped = false;
  const CsgTree& tree = object.csg;
  if (tree.nodes.empty()) {
    skipped = true;
    return false;
  }
  const std::vector<CsgLeaf> leaves = tree.leaves(scene.meshes);
  const size_t parts0 = parts_.size(), leaves0 = leaves_.size(), meshes0 = meshes_.size();
  auto give_up = [&](bool skip) {
    parts_.resize(parts0);
    leaves_.resize(leaves0);
    meshes_.resize(meshes0);
    skipped = skip;
    return false;
  };
  const glm::dmat4 world(object.transform);
  const glm::dmat4 to_ray = space.matrix();
  std::vector<bvh::Box> leaf_box;
  std::vector<uint32_t> leaf_index(tree.nodes.size(), 0);
  uint32_t surface = 0;
  for (const CsgLeaf& l : leaves) {
    const CsgNode& n = tree.nodes[l.node];
    const glm::dmat4 m = to_ray * world * l.to_object;
    const glm::dmat4 inv = glm::inverse(m);
    if (!finite(m) || !finite(inv)) return give_up(true);
    Leaf leaf{};
    leaf.kind = n.op;
    for (int i = 0; i < 3; ++i) {
      leaf.space.row[i] = glm::dvec4(inv[0][i], inv[1][i], inv[2][i], inv[3][i]);
    }
    leaf.face = first_face + int32_t(l.first_face);
    leaf.surface = surface;
    bvh::Box b;
    if (n.op == Op::kSphere) {
      leaf.space.center = glm::dvec3(n.sphere.center);
      leaf.space.radius = n.sphere.radius;
      b = world_box(m, leaf.space.center - leaf.space.radius,
                    leaf.space.center + leaf.space.radius);
      surface += 1;
    } else if (n.op == Op::kBox) {
      leaf.lo = glm::dvec3(n.min);
      leaf.hi = glm::dvec3(n.max);
      b = world_box(m, leaf.lo, leaf.hi);
      surface += 6;
    } else {
      if (n.mesh >= scene.meshes.size()) return give_up(true);
      const Mesh& mesh = scene.meshes[n.mesh];
      // World corners as a mesh object's (core/flat_scene), moved to ray space as RayScene moves
      // them, and triangulated as core/triangle_scene does it: its triangles are the mesh
      // object's.
      FlatScene flat;
      append_mesh(flat, mesh, world * l.to_object, leaf.face);
      const glm::vec3 s(space.shift);
      const auto scale = float(space.scale);
      for (glm::vec3& p : flat.positions) {
        p = (p - s) * scale;
        if (!finite(p)) return give_up(true);
      }
      const TriangleScene ts = triangulate(std::move(flat));
      std::vector<Prim> tris(ts.triangles.size());
      for (size_t t = 0; t < tris.size(); ++t) {
        const glm::uvec3& v = ts.triangles[t];
        const HugeVector<glm::vec3>& at = ts.flat.positions;
        tris[t] = {at[v.x], ts.tri_face[t], at[v.y], kTriangle, at[v.z], 0};
      }
      const bvh::Bvh binary = bvh::build_bvh(tris.size(), [&](size_t i) {
        bvh::Box tb;
        tb.grow(tris[i].a);
        tb.grow(tris[i].b);
        tb.grow(tris[i].c);
        return tb;
      });
      LeafMesh lm;
      lm.wide = bvh::collapse(binary);
      lm.prims.resize(binary.order.size());
      for (size_t i = 0; i < lm.prims.size(); ++i) lm.prims[i] = tris[binary.order[i]];
      if (!lm.wide.nodes.empty()) b = lm.wide.root_box;
      // Wound inside out (a mirroring transform, or a mesh facing inwards): the triangles face
      // into the solid they enclose, so entering and leaving swap.
      double volume = 0;
      for (const Prim& t : tris) {
        volume += glm::dot(glm::dvec3(t.a), glm::cross(glm::dvec3(t.b), glm::dvec3(t.c)));
      }
      leaf.mesh = uint32_t(meshes_.size());
      leaf.mirrored = volume < 0;
      surface += uint32_t(lm.prims.size());
      meshes_.push_back(std::move(lm));
    }
    if (!b.empty()) pad(b);
    leaf_index[l.node] = uint32_t(leaf_box.size());
    leaf_box.push_back(b);
    leaves_.push_back(leaf);
  }

  // The tree in pre-order, so children follow their parents.
  const auto base = uint32_t(parts_.size());
  struct Todo {
    uint32_t node, parent;
    bool right;
  };
  std::vector<Todo> todo{{0u, 0u, false}};
  while (!todo.empty()) {
    const Todo t = todo.back();
    todo.pop_back();
    const CsgNode& n = tree.nodes[t.node];
    const auto k = uint32_t(parts_.size()) - base;
    if (k > 0) (t.right ? parts_[base + t.parent].right : parts_[base + t.parent].left) = k;
    Part p{n.op, 0, 0, 0, bvh::Box{}};
    if (n.leaf()) {
      p.leaf = uint32_t(leaves0) + leaf_index[t.node];
      p.box = leaf_box[leaf_index[t.node]];
    } else {
      for (const uint32_t c : {n.left, n.right}) {
        if (c <= t.node || c >= tree.nodes.size()) return give_up(true);  // not a valid tree
      }
      todo.push_back({n.right, k, true});
      todo.push_back({n.left, k, false});
    }
    parts_.push_back(p);
  }
  const auto count = uint32_t(parts_.size()) - base;
  for (uint32_t k = count; k-- > 0;) {
    Part& p = parts_[base + k];
    if (p.op == Op::kUnion) {
      p.box = parts_[base + p.left].box;
      p.box.grow(parts_[base + p.right].box);
    } else if (p.op == Op::kIntersection) {
      p.box = intersection(parts_[base + p.left].box, parts_[base + p.right].box);
    } else if (p.op == Op::kDifference) {
      p.box = parts_[base + p.left].box;
    }
  }
  box = parts_[base].box;
  if (box.empty()) return give_up(false);
  solids_.push_back({base,
                     count,
                     uint32_t(leaves0),
                     uint32_t(leaves.size()),
                     {box.lo.x, box.lo.y, box.lo.z, box.hi.x, box.hi.y, box.hi.z}});
  return true;
}

void CsgSolids::leaf_intervals(const Ray& line, const Leaf& leaf, Scratch& sc,
                               std::vector<CsgBound>& out) const {
  out.clear();
  if (leaf.kind == Op::kSphere) {
    double t0, t1;
    if (sphere_roots(line, leaf.space, t0, t1) && t0 < t1) {
      out.push_back({t0, leaf.surface});
      out.push_back({t1, leaf.surface});
    }
    return;
  }
  if (leaf.kind == Op::kBox) {
    const glm::dvec4 o4(glm::dvec3(line.org), 1.0), d4(glm::dvec3(line.dir), 0.0);
    double enter = -kInf, leave = kInf;
    uint32_t face_in = 0, face_out = 0;
    for (uint32_t k = 0; k < 3; ++k) {
      const double o = glm::dot(leaf.space.row[k], o4), d = glm::dot(leaf.space.row[k], d4);
      if (d == 0) {
        // Parallel to the slab: inside it or never (a line in a face plane touches no inside).
        if (!(o > leaf.lo[k] && o < leaf.hi[k])) return;
        continue;
      }
      double t_lo = (leaf.lo[k] - o) / d, t_hi = (leaf.hi[k] - o) / d;
      uint32_t f_lo = 2 * k, f_hi = 2 * k + 1;
      if (d < 0) {
        std::swap(t_lo, t_hi);
        std::swap(f_lo, f_hi);
      }
      if (t_lo > enter) {
        enter = t_lo;
        face_in = f_lo;
      }
      if (t_hi < leave) {
        leave = t_hi;
        face_out = f_hi;
      }
    }
    if (enter < leave) {
      out.push_back({enter, leaf.surface + face_in});
      out.push_back({leave, leaf.surface + face_out});
    }
    return;
  }
  const LeafMesh& mesh = meshes_[leaf.mesh];
  std::vector<Crossing>& cross = sc.crossings;
  cross.clear();
  collect_crossings(line, mesh.wide, mesh.prims, leaf.surface, leaf.mirrored, sc.hits, cross);
  std::sort(cross.begin(), cross.end(), [](const Crossing& a, const Crossing& b) {
    return a.t < b.t || (a.t == b.t && a.sub < b.sub);
  });
  // Inside where the winding count is > 0; crossings at the same t are taken together.
  int winding = 0;
  for (size_t i = 0; i < cross.size();) {
    const double t = cross[i].t;
    const bool was = winding > 0;
    uint32_t in = 0, outward = 0;
    for (; i < cross.size() && cross[i].t == t; ++i) {
      winding += cross[i].step;
      (cross[i].step > 0 ? in : outward) = cross[i].sub;
    }
    if ((winding > 0) != was) out.push_back({t, winding > 0 ? in : outward});
  }
  if (out.size() % 2 == 1) out.pop_back();  // unbalanced crossings (rounding): keep lists paired
}

void CsgSolids::evaluate(const Ray& ray, const Solid& s, Scratch& sc) const {
  if (sc.lists.size() < s.parts) sc.lists.resize(s.parts);
  sc.live.assign(s.parts, 0);
  const Part* parts = parts_.data() + s.part;
  const Ray line = whole_line(ray);
  // Top down: a part is tested only if its parent's box meets the line.
  sc.live[0] = meets(line, parts[0].box);
  for (uint32_t k = 0; k < s.parts; ++k) {
    if (!sc.live[k] || is_leaf(parts[k].op)) continue;
    sc.live[parts[k].left] = meets(line, parts[parts[k].left].box);
    sc.live[parts[k].right] = meets(line, parts[parts[k].right].box);
  }
  // Bottom up: children come after their parents.
  for (uint32_t k = s.parts; k-- > 0;) {
    std::vector<CsgBound>& out = sc.lists[k];
    const Part& p = parts[k];
    if (!sc.live[k]) {
      out.clear();
    } else if (is_leaf(p.op)) {
      leaf_intervals(line, leaves_[p.leaf], sc, out);
    } else {
      combine(p.op, sc.lists[p.left], sc.lists[p.right], out);
    }
  }
}

void CsgSolids::intervals(const Ray& ray, uint32_t solid, std::vector<CsgBound>& out) const {
  out.clear();
  if (!ray.valid) return;
  Scratch& sc = scratch();
  evaluate(ray, solids_[solid], sc);
  out = sc.lists[0];
}

template <class F>
void CsgSolids::for_each_boundary(const Ray& ray, uint32_t solid, float tmax, F&& f) const {
  const Solid& s = solids_[solid];
  float enter;
  // The whole line is needed only when the segment [tnear, tmax) can reach the solid.
  if (!hit_box(s.box, ray, tmax, enter)) return;
  Scratch& sc = scratch();
  evaluate(ray, s, sc);
  const std::vector<CsgBound>& result = sc.lists[0];
  for (size_t k = 0; k < result.size(); ++k) {
    const auto t = static_cast<float>(result[k].t);
    if (t < ray.tnear) continue;
    if (!(t < tmax)) return;
    // Even bounds enter the result: front faces.
    const int8_t sign = k % 2 == 0 ? kFrontSign : static_cast<int8_t>(-kFrontSign);
    if (ray.keep_sign != 0 && sign != ray.keep_sign) continue;
    if (!f(t, result[k].sub)) return;
  }
}

bool CsgSolids::intersect(const Ray& ray, uint32_t solid, uint32_t prim, Hit& hit) const {
  bool found = false;
  for_each_boundary(ray, solid, hit.t, [&](float t, uint32_t sub) {
    hit = {t, prim, 0, 0, sub};
    found = true;
    return false;  // the first is the nearest
  });
  return found;
}

void CsgSolids::intersect_all(const Ray& ray, uint32_t solid, uint32_t prim, float tmax,
                              std::vector<Hit>& out) const {
  for_each_boundary(ray, solid, tmax, [&](float t, uint32_t sub) {
    out.push_back({t, prim, 0, 0, sub});
    return true;
  });
}

const CsgSolids::Leaf& CsgSolids::leaf_of(const Solid& s, uint32_t surface) const {
  const Leaf* first = leaves_.data() + s.leaf;
  const Leaf* last = first + s.leaves;
  const Leaf* it = std::upper_bound(first, last, surface,
                                    [](uint32_t v, const Leaf& l) { return v < l.surface; });
  return *(it - 1);
}

int32_t CsgSolids::face_of(uint32_t solid, uint32_t sub) const {
  const uint32_t surface = sub & ~kFlip;
  const Leaf& leaf = leaf_of(solids_[solid], surface);
  switch (leaf.kind) {
    case Op::kSphere:
      return leaf.face;
    case Op::kBox:
      return leaf.face + int32_t(surface - leaf.surface);
    default:
      return meshes_[leaf.mesh].prims[surface - leaf.surface].face;
  }
}

const Prim* CsgSolids::triangle(uint32_t solid, uint32_t sub) const {
  const uint32_t surface = sub & ~kFlip;
  const Leaf& leaf = leaf_of(solids_[solid], surface);
  return leaf.kind == Op::kMesh ? &meshes_[leaf.mesh].prims[surface - leaf.surface] : nullptr;
}

glm::dvec3 CsgSolids::normal(uint32_t solid, uint32_t sub, const glm::dvec3& point) const {
  const uint32_t surface = sub & ~kFlip;
  const Leaf& leaf = leaf_of(solids_[solid], surface);
  const glm::dvec4* row = leaf.space.row;
  glm::dvec3 n;
  if (leaf.kind == Op::kSphere) {
    // The object-space normal through the inverse transpose.
    const glm::dvec4 q(point, 1.0);
    const glm::dvec3 local =
        glm::dvec3(glm::dot(row[0], q), glm::dot(row[1], q), glm::dot(row[2], q)) -
        leaf.space.center;
    n = glm::dvec3(row[0]) * local.x + glm::dvec3(row[1]) * local.y + glm::dvec3(row[2]) * local.z;
  } else if (leaf.kind == Op::kBox) {
    const uint32_t face = surface - leaf.surface;
    n = glm::dvec3(row[face / 2]) * (face % 2 == 1 ? 1.0 : -1.0);
  } else {
    const Prim& p = meshes_[leaf.mesh].prims[surface - leaf.surface];
    const glm::dvec3 a(p.a), b(p.b), c(p.c);
    n = glm::cross(b - a, c - a) * (leaf.mirrored ? -1.0 : 1.0);
  }
  return sub & kFlip ? -n : n;
}

}  // namespace vsd::raycast
