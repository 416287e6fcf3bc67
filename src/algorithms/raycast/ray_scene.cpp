#include "algorithms/raycast/ray_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "core/polygon.hpp"

namespace vsd::raycast {

namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The box is wholly outside one of the planes, by more than the rays' float rounding (a few ulps
// of the coordinates involved) could carry a ray.
bool outside(const Frustum& f, const glm::vec3& lo, const glm::vec3& hi) {
  for (int k = 0; k < 4; ++k) {
    const glm::dvec3& n = f.normal[k];
    // The corner farthest along the normal.
    const glm::dvec3 p(n.x > 0 ? hi.x : lo.x, n.y > 0 ? hi.y : lo.y, n.z > 0 ? hi.z : lo.z);
    const double slack = 4 * std::numeric_limits<float>::epsilon() * glm::length(n) *
                         (2 * glm::length(f.point[k]) + glm::length(p));
    if (glm::dot(n, p - f.point[k]) < -slack) return true;
  }
  return false;
}

}  // namespace

Frustum make_frustum(const glm::dvec3 (&origin)[4], const glm::dvec3 (&direction)[4]) {
  Frustum f;
  glm::dvec3 centre(0.0);
  for (int k = 0; k < 4; ++k) centre += (origin[k] + direction[k]) * 0.25;
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    // Holds ray k and the point at t = 1 on ray j: for a common origin (perspective) that is the
    // plane of the two directions, for a common direction (orthographic) the plane of the two
    // parallel rays.
    glm::dvec3 n = glm::cross(direction[k], origin[j] + direction[j] - origin[k]);
    if (glm::dot(n, centre - origin[k]) < 0) n = -n;
    f.point[k] = origin[k];
    f.normal[k] = n;
  }
  return f;
}

glm::dvec3 RayScene::normal(const Hit& hit, const glm::dvec3& point) const {
  const Prim& p = prims_[hit.prim];
  glm::dvec3 n;
  if (p.shape == kTriangle) {
    const glm::dvec3 a(p.a), b(p.b), c(p.c);
    n = glm::cross(b - a, c - a);
  } else {
    const SpherePrim& s = spheres_[shape_index(p.shape)];
    const glm::dvec4 q(point, 1.0);
    const glm::dvec3 local =
        glm::dvec3(glm::dot(s.row[0], q), glm::dot(s.row[1], q), glm::dot(s.row[2], q)) - s.center;
    n = glm::dvec3(s.row[0]) * local.x + glm::dvec3(s.row[1]) * local.y +
        glm::dvec3(s.row[2]) * local.z;
  }
  const double len = glm::length(n);
  return len > 0 ? n / len : glm::dvec3(0.0);
}

uint32_t RayScene::entry_node(const Frustum& frustum) const {
  if (bvh_.nodes.empty()) return kNoNode;
  const Node* nodes = bvh_.nodes.data();
  if (outside(frustum, nodes[0].lo(), nodes[0].hi())) return kNoNode;
  uint32_t index = 0;
  while (nodes[index].count == 0) {
    const uint32_t left = index + 1, right = nodes[index].offset;
    const bool l = !outside(frustum, nodes[left].lo(), nodes[left].hi());
    const bool r = !outside(frustum, nodes[right].lo(), nodes[right].hi());
    if (l && r) break;
    if (!l && !r) return kNoNode;
    index = l ? left : right;
  }
  return index;
}

namespace {

// A triangle before the BVH: corners as indices into the world positions. Small, because the
// build's memory is mostly first-touch page faults.
struct Tri {
  uint32_t v[3];
  int32_t face;
};

// Triangles as core/triangle_scene's flatten() makes them (the same world positions, the same
// triangulation, so results match every TriangleScene user bit for bit), appended to `tris`, but
// without the per-face normals, and in parallel: a triangle face stays itself, a larger polygon
// goes through triangulate_polygon, which gives corners - 2 triangles.
void triangulate_object(const Mesh& mesh, const glm::mat4& transform, int32_t first_face,
                        HugeVector<glm::vec3>& world, HugeVector<Tri>& tris) {
  const glm::dmat4 m(transform);
  const auto base = uint32_t(world.size());
  world.resize(base + mesh.positions.size());
  tbb::parallel_for(size_t(0), mesh.positions.size(), [&](size_t i) {
    world[base + i] = glm::vec3(m * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
  });
  const size_t faces = mesh.face_count();
  const size_t first = tris.size();
  tris.resize(first + mesh.indices.size() - 2 * faces);  // sum over faces of (corners - 2)
  tbb::parallel_for(tbb::blocked_range<size_t>(0, faces, 1024), [&](const auto& r) {
    std::vector<glm::dvec3> corners;
    std::vector<glm::uvec3> local;
    for (size_t f = r.begin(); f != r.end(); ++f) {
      const uint32_t begin = mesh.face_offsets[f], n = mesh.face_offsets[f + 1] - begin;
      Tri* t = tris.data() + first + (begin - 2 * f);
      const int32_t face = first_face + int32_t(f);
      const uint32_t* idx = mesh.indices.data() + begin;
      if (n == 3) {
        *t = Tri{{base + idx[0], base + idx[1], base + idx[2]}, face};
        continue;
      }
      corners.clear();
      for (uint32_t i = 0; i < n; ++i) corners.emplace_back(world[base + idx[i]]);
      local.clear();
      triangulate_polygon(corners, local);
      for (const glm::uvec3& l : local) {
        *t++ = Tri{{base + idx[l.x], base + idx[l.y], base + idx[l.z]}, face};
      }
    }
  });
}

}  // namespace

void RayScene::build(const Scene& scene) {
  const std::vector<int32_t> first_face = scene.first_face_ids();
  HugeVector<glm::vec3> world;
  HugeVector<Tri> tris;  // scene order
  // Sized once: growing them object by object would copy them and touch fresh pages each time.
  size_t positions = 0, triangles = 0;
  for (const Object& obj : scene.objects) {
    if (obj.kind != Object::Kind::kMesh) continue;
    const Mesh& mesh = scene.meshes[obj.mesh];
    positions += mesh.positions.size();
    triangles += mesh.indices.size() - 2 * mesh.face_count();
  }
  world.reserve(positions);
  tris.reserve(triangles);
  spheres_.clear();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind == Object::Kind::kMesh) {
      triangulate_object(scene.meshes[obj.mesh], obj.transform, first_face[o], world, tris);
    }
  }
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

  std::vector<Box> sphere_boxes;
  std::vector<int32_t> sphere_faces;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (obj.kind != Object::Kind::kSphere) continue;
    const glm::dmat4 m(obj.transform);
    const glm::dmat4 inv = glm::inverse(m);
    const glm::dvec3 c(obj.sphere.center);
    const double r = obj.sphere.radius;
    Box b;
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
    spheres_.push_back(s);
  }

  // Primitive i < triangles_ is tris[i]; the others are the spheres.
  bvh_ = build_bvh(tris.size() + spheres_.size(), [&](size_t i) {
    if (i >= tris.size()) return sphere_boxes[i - tris.size()];
    Box b;
    for (uint32_t v : tris[i].v) b.grow(world[v]);
    return b;
  });
  prims_.resize(bvh_.order.size());
  tbb::parallel_for(size_t(0), prims_.size(), [&](size_t i) {
    const uint32_t src = bvh_.order[i];
    if (src >= tris.size()) {
      const uint32_t k = src - uint32_t(tris.size());
      prims_[i] = Prim{glm::vec3(0.0f), sphere_faces[k], glm::vec3(0.0f),
                       shape_ref(Shape::kSphere, k), glm::vec3(0.0f)};
      return;
    }
    const Tri& t = tris[src];
    prims_[i] = Prim{world[t.v[0]], t.face, world[t.v[1]], kTriangle, world[t.v[2]]};
  });
}

}  // namespace vsd::raycast
