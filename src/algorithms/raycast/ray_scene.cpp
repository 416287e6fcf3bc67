#include "algorithms/raycast/ray_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/finite.hpp"
#include "core/flat_scene.hpp"
#include "core/polygon.hpp"
#include "vsd/error.hpp"

namespace vsd::raycast {

namespace {}  // namespace

std::optional<PolygonPrim> polygon_plane(std::span<const glm::vec3> corners) {
  const size_t n = corners.size();
  glm::dvec3 center(0.0);
  double largest = 0;
  for (const glm::vec3& c : corners) {
    center += glm::dvec3(c);
    largest =
        std::max({largest, std::fabs(double(c.x)), std::fabs(double(c.y)), std::fabs(double(c.z))});
  }
  center /= double(n);
  glm::dvec3 normal(0.0);
  double radius = 0;
  for (size_t i = 0; i < n; ++i) {
    // Newell's sum, relative to the centroid (smaller terms, the same normal).
    const glm::dvec3 a = glm::dvec3(corners[i]) - center;
    const glm::dvec3 b = glm::dvec3(corners[(i + 1) % n]) - center;
    normal +=
        glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    radius = std::max(radius, glm::length(a));
  }
  const double len = glm::length(normal);
  // Written so that NaN (a non-finite corner) fails every test.
  if (!(len > kDegenerate * radius * radius) || !std::isfinite(len)) return std::nullopt;
  normal /= len;
  const double tolerance = kPlanarity * radius + kRounding * largest;
  for (const glm::vec3& c : corners) {
    if (!(std::fabs(glm::dot(normal, glm::dvec3(c) - center)) <= tolerance)) return std::nullopt;
  }
  return PolygonPrim{0, 0, normal, center};
}

glm::dvec3 RayScene::normal(const Hit& hit, const glm::dvec3& point) const {
  const Prim& p = prims_[hit.prim];
  glm::dvec3 n;
  if (p.shape == kTriangle) {
    const glm::dvec3 a(p.a), b(p.b), c(p.c);
    n = glm::cross(b - a, c - a);
  } else {
    switch (shape_kind(p.shape)) {
      case Shape::kCsg:
        n = shapes_.csg.normal(shape_index(p.shape), hit.sub, point);
        break;
      case Shape::kPolygon:
        return shapes_.polygons[shape_index(p.shape)].normal;
      case Shape::kPlane:
        return planes_[shape_index(p.shape)].normal;
      case Shape::kSphere: {
        const SpherePrim& s = shapes_.spheres[shape_index(p.shape)];
        const glm::dvec4 q(point, 1.0);
        const glm::dvec3 local =
            glm::dvec3(glm::dot(s.row[0], q), glm::dot(s.row[1], q), glm::dot(s.row[2], q)) -
            s.center;
        n = glm::dvec3(s.row[0]) * local.x + glm::dvec3(s.row[1]) * local.y +
            glm::dvec3(s.row[2]) * local.z;
        break;
      }
    }
  }
  const double len = glm::length(n);
  return len > 0 ? n / len : glm::dvec3(0.0);
}

namespace {

// pbrt's gamma(n) for float: n u / (1 - n u), u = 2^-24.
constexpr double gamma_float(int n) {
  const double u = 0x1p-24;
  return n * u / (1 - n * u);
}

double max_abs(const glm::dvec3& v) {
  return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}

// How far from `point` on the triangle the float watertight test may see the triangle's plane, in
// any direction: its sheared corners are rounded relative to a ray origin at the point, so the
// error grows with the corners' distances from it (for any ray direction: the same in every
// coordinate).
double triangle_rounding(const Prim& t, const glm::dvec3& point) {
  return gamma_float(16) * (max_abs(glm::dvec3(t.a) - point) + max_abs(glm::dvec3(t.b) - point) +
                            max_abs(glm::dvec3(t.c) - point));
}

}  // namespace

glm::vec3 offset_origin(const SurfacePoint& s, const glm::dvec3& w) {
  const double d = glm::dot(glm::abs(s.normal), s.error);
  const glm::dvec3 offset = s.normal * (glm::dot(w, s.normal) < 0 ? -d : d);
  const glm::dvec3 p = s.point + offset;
  glm::vec3 o;
  for (int k = 0; k < 3; ++k) {
    float f = static_cast<float>(p[k]);
    if (offset[k] > 0 && double(f) < p[k])
      f = std::nextafter(f, std::numeric_limits<float>::infinity());
    if (offset[k] < 0 && double(f) > p[k])
      f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    o[k] = f;
  }
  return o;
}

SurfacePoint RayScene::surface_point(const Ray& ray, const Hit& hit) const {
  const Prim& p = prims_[hit.prim];
  const glm::dvec3 o(ray.org), d(ray.dir);
  glm::dvec3 point = o + double(hit.t) * d;
  if (p.shape == kTriangle) {
    const double b1 = hit.u, b2 = hit.v, b0 = 1 - b1 - b2;
    point = b0 * glm::dvec3(p.a) + b1 * glm::dvec3(p.b) + b2 * glm::dvec3(p.c);
    return {point, glm::dvec3(triangle_rounding(p, point)), normal(hit, point)};
  }
  const auto onto_plane = [&](const glm::dvec3& n, const glm::dvec3& at) {
    point -= n * glm::dot(n, point - at);
  };
  // The other tests work in double: their rounding is far below the point's own (pbrt's bound for
  // a computed point, gamma(7) |p|).
  glm::dvec3 error(0.0);
  switch (shape_kind(p.shape)) {
    case Shape::kPolygon: {
      const PolygonPrim& poly = shapes_.polygons[shape_index(p.shape)];
      onto_plane(poly.normal, poly.center);
      break;
    }
    case Shape::kPlane: {
      const PlanePrim& plane = planes_[shape_index(p.shape)];
      onto_plane(plane.normal, plane.point);
      break;
    }
    case Shape::kSphere: {
      // The double root whose float is hit.t (the test rounded it): exact to double precision.
      double t0, t1;
      if (sphere_roots(ray, shapes_.spheres[shape_index(p.shape)], t0, t1)) {
        point = o + (static_cast<float>(t0) == hit.t ? t0 : t1) * d;
      }
      break;
    }
    case Shape::kCsg: {
      if (const Prim* t = shapes_.csg.triangle(shape_index(p.shape), hit.sub)) {
        // A mesh leaf's crossing comes from the float triangle test, whose t may be several ulps
        // off (relative to the ray's origin, which can be far): moved onto the triangle's plane,
        // the point is as good as a triangle hit's.
        const glm::dvec3 a(t->a), n = glm::cross(glm::dvec3(t->b) - a, glm::dvec3(t->c) - a);
        if (glm::length(n) > 0) onto_plane(glm::normalize(n), a);
        error = glm::dvec3(triangle_rounding(*t, point));
      } else {
        // A sphere's or a box's t is exact in double; the bound takes its rounding to float.
        error = glm::dvec3(0x1p-24 * max_abs(double(hit.t) * d));
      }
      break;
    }
  }
  error += gamma_float(7) * glm::abs(point);
  return {point, error, normal(hit, point)};
}

namespace {

// Whether the packet's rays can go down the tree together: valid, with one axis permutation and
// culling mode.
bool together(const Packet& packet) {
  const Ray& r0 = packet.ray[0];
  for (int l = 0; l < packet.size; ++l) {
    const Ray& r = packet.ray[l];
    if (!r.valid || r.kx != r0.kx || r.ky != r0.ky || r.keep_sign != r0.keep_sign) return false;
  }
  return true;
}

}  // namespace

bool RayScene::intersect(Packet& packet, const bvh::Entry& start) const {
  if (!planes_.empty()) {
    for (int l = 0; l < packet.size; ++l) {
      if (packet.ray[l].valid)
        intersect_planes<false>(packet.ray[l], packet.hit[l], packet.counts[l]);
    }
  }
  if (start.wide == bvh::kNoNode || wide_.nodes.empty()) return true;
  if (together(packet)) {
    traverse_packet(tree(), packet, start);
    return true;
  }
  for (int l = 0; l < packet.size; ++l) {
    if (packet.ray[l].valid)
      traverse(tree(), packet.ray[l], packet.hit[l], packet.counts[l], start.wide, false);
  }
  return false;
}

void RayScene::intersect(PacketRays& packet, const bvh::Entry& start) const {
  if (!planes_.empty()) {
    for (int l = 0; l < packet.size; ++l) {
      if (packet.t[l] == -std::numeric_limits<float>::infinity()) continue;  // no ray in the lane
      Hit hit = packet.hit(l);
      RayCounts counts;
      intersect_planes<false>(packet.ray(l), hit, counts);
      packet.set_hit(l, hit);
      packet.tests[l] += counts.tests;
    }
  }
  if (start.wide == bvh::kNoNode || wide_.nodes.empty()) return;
  traverse_packet(tree(), packet, start);
}

void RayScene::intersect_many(std::span<Ray> rays, std::span<Hit> hits, bool any_hit) const {
  if (!planes_.empty()) {
    RayCounts counts;
    for (size_t i = 0; i < rays.size(); ++i) {
      if (!rays[i].valid) continue;
      const bool on_plane = any_hit ? intersect_planes<true>(rays[i], hits[i], counts)
                                    : intersect_planes<false>(rays[i], hits[i], counts);
      if (any_hit && on_plane) rays[i].valid = false;
    }
  }
  if (wide_.nodes.empty()) return;
  thread_local std::vector<RayCounts> counts;
  counts.assign(rays.size(), RayCounts{});
  if (interleave_) return traverse_many(tree(), rays, hits, counts, any_hit);
  for (size_t i = 0; i < rays.size(); ++i) {
    if (rays[i].valid) traverse(tree(), rays[i], hits[i], counts[i], 0, any_hit);
  }
}

bool RayScene::coherent(const Packet& packet) const {
  if (packet.size == 0) return false;
  // cos(d, d0) >= kCoherentCos without square roots: (d . d0)^2 >= cos^2 |d|^2 |d0|^2, d . d0 > 0.
  const glm::vec3 d0 = packet.ray[0].dir;
  const float cos2 = float(kCoherentCos * kCoherentCos) * glm::dot(d0, d0);
  glm::vec3 lo = packet.ray[0].org, hi = lo;
  for (int l = 0; l < packet.size; ++l) {
    const Ray& r = packet.ray[l];
    const float along = glm::dot(r.dir, d0);
    if (!r.valid || !(r.tnear >= 0) || !(along > 0) ||
        !(along * along >= cos2 * glm::dot(r.dir, r.dir))) {
      return false;
    }
    lo = glm::min(lo, r.org), hi = glm::max(hi, r.org);
  }
  return glm::length(glm::dvec3(hi - lo)) <= coherent_spread();
}

void RayScene::intersect(std::span<PacketRays* const> packets, const bvh::Entry& start) const {
  if (!planes_.empty() || start.wide == bvh::kNoNode || wide_.nodes.empty()) {
    for (PacketRays* p : packets) intersect(*p, start);
    return;
  }
  traverse_packets(tree(), packets, start);
}

bool RayScene::occluded(Packet& packet) const {
  if (!planes_.empty() || packet.size == 0 || !together(packet)) return false;
  for (int l = 0; l < packet.size; ++l) {
    if (!(packet.ray[l].tnear >= 0)) return false;
  }
  if (wide_.nodes.empty()) return true;  // nothing to hit: every hit stays kTriangle
  return occluded_packet(tree(), packet, 0);
}

void RayScene::intersect_all(const Ray& ray, float tmax, std::vector<Hit>& out,
                             RayCounts& counts) const {
  if (!ray.valid) return;
  counts.tests += uint32_t(planes_.size());
  for (uint32_t k = 0; k < planes_.size(); ++k) {
    Hit h;
    h.t = tmax;
    if (intersect_plane(ray, planes_[k], planes_begin_ + k, h)) out.push_back(h);
  }
  traverse_all(tree(), ray, tmax, out, counts);
}

namespace {

// A triangle before the BVH: corners as indices into the positions. Small, because the build's
// memory is mostly first-touch page faults.
struct Tri {
  uint32_t v[3];
  int32_t face;
};

// The primitives a run of polygons becomes, or (prefix sums) where a run's primitives start.
struct Counts {
  size_t tris = 0, polygons = 0, corners = 0;
};

constexpr size_t kFaceBlock = 1024;

// The flat scene's polygons, in parallel: a triangle stays itself, a polygon that polygon_plane()
// accepts, of at most kMaxPolygonPrimCorners corners, becomes one polygon (its corners copied to
// `corners`), any other goes through triangulate_polygon as core/triangle_scene does it (the same
// positions, the same triangles). Two passes over blocks of polygons: count, then fill from each
// block's offsets, so the result does not depend on the thread count.
void add_polygons(const FlatScene& flat, HugeVector<Tri>& tris, std::vector<PolygonPrim>& polygons,
                  std::vector<int32_t>& polygon_faces, HugeVector<glm::vec3>& corners) {
  const size_t faces = flat.polygons();
  const size_t blocks = (faces + kFaceBlock - 1) / kFaceBlock;
  const auto gather = [&](size_t f, std::vector<glm::vec3>& out) {
    out.clear();
    for (uint32_t v : flat.polygon(f)) out.push_back(flat.positions[v]);
  };
  std::vector<Counts> at(blocks + 1);
  tbb::parallel_for(size_t(0), blocks, [&](size_t block) {
    std::vector<glm::vec3> face;
    Counts& c = at[block + 1];
    for (size_t f = block * kFaceBlock, end = std::min(faces, f + kFaceBlock); f < end; ++f) {
      const size_t n = flat.polygon(f).size();
      if (n == 3) {
        ++c.tris;
        continue;
      }
      gather(f, face);
      if (n <= kMaxPolygonPrimCorners && polygon_plane(face)) {
        ++c.polygons;
        c.corners += n;
      } else {
        c.tris += n - 2;
      }
    }
  });
  for (size_t b = 0; b < blocks; ++b) {
    at[b + 1] = {at[b].tris + at[b + 1].tris, at[b].polygons + at[b + 1].polygons,
                 at[b].corners + at[b + 1].corners};
  }
  tris.resize(at[blocks].tris);
  polygons.resize(at[blocks].polygons);
  polygon_faces.resize(at[blocks].polygons);
  corners.resize(at[blocks].corners);
  tbb::parallel_for(size_t(0), blocks, [&](size_t block) {
    std::vector<glm::vec3> face;
    std::vector<glm::dvec3> exact;
    std::vector<glm::uvec3> local;
    Counts c = at[block];
    for (size_t f = block * kFaceBlock, end = std::min(faces, f + kFaceBlock); f < end; ++f) {
      const std::span<const uint32_t> idx = flat.polygon(f);
      const auto n = uint32_t(idx.size());
      const int32_t id = flat.face[f];
      if (n == 3) {
        tris[c.tris++] = Tri{{idx[0], idx[1], idx[2]}, id};
        continue;
      }
      gather(f, face);
      std::optional<PolygonPrim> plane;
      if (n <= kMaxPolygonPrimCorners) plane = polygon_plane(face);
      if (plane) {
        plane->first = uint32_t(c.corners);
        plane->count = n;
        std::copy(face.begin(), face.end(), corners.begin() + std::ptrdiff_t(c.corners));
        c.corners += n;
        polygon_faces[c.polygons] = id;
        polygons[c.polygons++] = *plane;
        continue;
      }
      exact.assign(face.begin(), face.end());
      local.clear();
      triangulate_polygon(exact, local);
      for (const glm::uvec3& l : local) tris[c.tris++] = Tri{{idx[l.x], idx[l.y], idx[l.z]}, id};
    }
  });
}

}  // namespace

glm::dmat4 RaySpace::matrix() const {
  return glm::scale(glm::dmat4(1.0), glm::dvec3(scale)) * glm::translate(glm::dmat4(1.0), -shift);
}

RaySpace ray_space(const Bounds& b) {
  RaySpace space;
  if (b.empty()) return space;
  double largest = 0;
  for (int k = 0; k < 3; ++k) {
    const double centre = 0.5 * (b.min[k] + b.max[k]), half = 0.5 * (b.max[k] - b.min[k]);
    // Each corner is then within a factor 2 of the shift, so subtracting it is exact.
    if (std::isfinite(centre) && std::isfinite(half) && std::fabs(centre) > 4 * half) {
      space.shift[k] = double(static_cast<float>(centre));
    }
    largest = std::max(
        {largest, std::fabs(b.min[k] - space.shift[k]), std::fabs(b.max[k] - space.shift[k])});
  }
  // Scenes of everyday sizes stay unscaled (their products are far inside float's range: 2^+-60
  // for three coordinates); others are scaled within float's normal range, so that scaling a
  // float corner stays exact.
  if (largest > 0 && std::isfinite(largest) && std::abs(std::ilogb(largest)) > 20) {
    space.scale = std::ldexp(1.0, std::clamp(-std::ilogb(largest), -126, 126));
  }
  return space;
}

void RayScene::build(const Scene& scene) {
  first_face_ = scene.first_face_ids();
  const std::vector<int32_t>& first_face = first_face_;
  space_ = ray_space(scene.bounds());
  const glm::dmat4 to_ray = space_.matrix();
  FlatScene flat = flatten(scene);
  HugeVector<glm::vec3>& world = flat.positions;  // in ray space from here on
  if (space_.shift != glm::dvec3(0.0) || space_.scale != 1) {
    const glm::vec3 s(space_.shift);
    const auto scale = float(space_.scale);
    tbb::parallel_for(size_t(0), world.size(), size_t(16384), [&](size_t begin) {
      for (size_t i = begin, end = std::min(world.size(), begin + 16384); i < end; ++i) {
        world[i] = (world[i] - s) * scale;
      }
    });
  }
  HugeVector<Tri> tris;  // scene order
  std::vector<int32_t> polygon_faces;
  shapes_.polygons.clear();
  shapes_.corners.clear();
  shapes_.spheres.clear();
  planes_.clear();
  add_polygons(flat, tris, shapes_.polygons, polygon_faces, shapes_.corners);
  // Only when some position is not finite do the triangles need a (sequential) filtering pass.
  const bool all_finite = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, world.size(), 16384), true,
      [&](const tbb::blocked_range<size_t>& r, bool ok) {
        for (size_t i = r.begin(); i != r.end() && ok; ++i) ok = finite(world[i]);
        return ok;
      },
      [](bool a, bool b) { return a && b; });
  const size_t all = tris.size();
  if (!all_finite) {
    const auto finite_tri = [&](const Tri& t) {
      return finite(world[t.v[0]]) && finite(world[t.v[1]]) && finite(world[t.v[2]]);
    };
    tris.erase(
        std::remove_if(tris.begin(), tris.end(), [&](const Tri& t) { return !finite_tri(t); }),
        tris.end());
  }
  skipped_ = all - tris.size();
  triangles_ = tris.size();

  std::vector<bvh::Box> sphere_boxes;
  std::vector<int32_t> sphere_faces, plane_faces;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind == Object::Kind::kPlane) {
      // The normal goes through the inverse transpose, so it stays normal to the moved plane.
      const glm::dmat4 m = to_ray * glm::dmat4(obj.transform);
      const glm::dvec3 point(m * glm::dvec4(glm::dvec3(obj.plane.point), 1.0));
      const glm::dvec3 normal =
          glm::transpose(glm::inverse(glm::dmat3(m))) * glm::dvec3(obj.plane.normal);
      const double len = glm::length(normal);
      if (!(len > 0 && std::isfinite(len) && std::isfinite(point.x + point.y + point.z))) {
        ++skipped_;
        continue;
      }
      planes_.push_back({point, normal / len});
      plane_faces.push_back(first_face[o]);
      continue;
    }
    if (obj.kind != Object::Kind::kSphere) continue;
    const glm::dmat4 m = to_ray * glm::dmat4(obj.transform);
    const glm::dmat4 inv = glm::inverse(m);
    const glm::dvec3 c(obj.sphere.center);
    const double r = obj.sphere.radius;
    bvh::Box b;
    bool ok = std::isfinite(r) && r > 0;
    // The world box of the object-space cube around the sphere (the ellipsoid lies inside it).
    for (int k = 0; k < 8; ++k) {
      const glm::dvec3 corner = c + r * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
      const glm::vec3 p(m * glm::dvec4(corner, 1.0));
      b.grow(p);
      ok = ok && finite(p);
    }
    SpherePrim s;
    for (int i = 0; i < 3; ++i) s.row[i] = glm::dvec4(inv[0][i], inv[1][i], inv[2][i], inv[3][i]);
    s.center = c;
    s.radius = r;
    ok = ok &&
         std::isfinite(s.row[0].x + s.row[0].y + s.row[0].z + s.row[0].w + s.row[1].x + s.row[1].y +
                       s.row[1].z + s.row[1].w + s.row[2].x + s.row[2].y + s.row[2].z + s.row[2].w);
    if (!ok) {
      ++skipped_;
      continue;
    }
    sphere_boxes.push_back(b);
    sphere_faces.push_back(first_face[o]);
    shapes_.spheres.push_back(s);
  }

  std::vector<bvh::Box> csg_boxes;
  std::vector<int32_t> csg_faces;
  shapes_.csg.clear();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind != Object::Kind::kCsg) continue;
    bvh::Box b;
    bool skipped = false;
    if (shapes_.csg.add(scene, obj, first_face[o], space_, b, skipped)) {
      csg_boxes.push_back(b);
      csg_faces.push_back(first_face[o]);
    }
    skipped_ += skipped;
  }

  if (std::max({shapes_.polygons.size(), shapes_.spheres.size(), planes_.size(),
                csg_boxes.size()}) > shape_index(kTriangle)) {
    throw Error(
        "raycast: more polygons, spheres, planes or CSG solids than a shape reference can index "
        "(2^28)");
  }
  // Primitive i < triangles_ is tris[i], then come the polygons, the spheres and the CSG solids.
  const size_t tri_polys = tris.size() + shapes_.polygons.size();
  const size_t csg_first = tri_polys + shapes_.spheres.size();
  bvh_ = bvh::build_bvh(csg_first + csg_boxes.size(), [&](size_t i) {
    if (i >= csg_first) return csg_boxes[i - csg_first];
    bvh::Box b;
    if (i >= tri_polys) return sphere_boxes[i - tri_polys];
    if (i >= tris.size()) {
      const PolygonPrim& p = shapes_.polygons[i - tris.size()];
      for (uint32_t k = p.first; k < p.first + p.count; ++k) b.grow(shapes_.corners[k]);
      return b;
    }
    for (uint32_t v : tris[i].v) b.grow(world[v]);
    return b;
  });
  wide_ = bvh::collapse(bvh_);
  interleave_ = bvh_.order.size() * sizeof(Prim) + wide_.nodes.size() * sizeof(bvh::WideNode) >
                kInterleaveBytes;
  // The planes follow the BVH's primitives in prims_, so a hit on one is described like any other.
  planes_begin_ = uint32_t(bvh_.order.size());
  prims_.resize(bvh_.order.size() + planes_.size());
  const auto other = [](int32_t face, uint32_t shape) {
    return Prim{glm::vec3(0.0f), face, glm::vec3(0.0f), shape, glm::vec3(0.0f), 0};
  };
  tbb::parallel_for(size_t(0), size_t(planes_begin_), [&](size_t i) {
    const uint32_t src = bvh_.order[i];
    if (src >= csg_first) {
      const auto k = uint32_t(src - csg_first);
      prims_[i] = other(csg_faces[k], shape_ref(Shape::kCsg, k));
    } else if (src >= tri_polys) {
      const auto k = uint32_t(src - tri_polys);
      prims_[i] = other(sphere_faces[k], shape_ref(Shape::kSphere, k));
    } else if (src >= tris.size()) {
      const auto k = uint32_t(src - tris.size());
      prims_[i] = other(polygon_faces[k], shape_ref(Shape::kPolygon, k));
    } else {
      const Tri& t = tris[src];
      prims_[i] = Prim{world[t.v[0]], t.face, world[t.v[1]], kTriangle, world[t.v[2]], 0};
    }
  });
  for (size_t k = 0; k < planes_.size(); ++k) {
    prims_[planes_begin_ + k] = other(plane_faces[k], shape_ref(Shape::kPlane, uint32_t(k)));
  }
}

}  // namespace vsd::raycast
