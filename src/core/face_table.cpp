#include "core/face_table.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include "core/polygon.hpp"

namespace vsd {

namespace {

glm::vec3 unit_or_zero(const glm::dvec3& n) {
  const double len = glm::length(n);
  return len > 0 ? glm::vec3(n / len) : glm::vec3(0.0f);
}

// A CSG object's faces get their planes and materials (a leaf's material, else the object's,
// else a mesh leaf's own); spheres keep a zero normal.
void add_csg_faces(const Scene& scene, const Object& o, size_t first, FaceTable& t) {
  const glm::dmat4 world(o.transform);
  std::vector<glm::dvec3> corners;
  for (const CsgLeaf& leaf : o.csg.leaves(scene.meshes)) {
    const CsgNode& n = o.csg.nodes[leaf.node];
    const glm::dmat4 m = world * leaf.to_object;
    const size_t f0 = first + leaf.first_face;
    const uint32_t material = n.material.value_or(o.material.value_or(0));
    for (size_t f = 0; f < leaf.faces; ++f) t.material[f0 + f] = material;
    if (n.op == CsgNode::Op::kBox) {
      // Face 2k + s is the slab of axis k at min (s = 0) or max (s = 1).
      const glm::dmat3 normal_to_world = glm::inverse(glm::transpose(glm::dmat3(m)));
      for (int f = 0; f < 6; ++f) {
        glm::dvec3 local(0.0), corner(n.min);
        local[f / 2] = f % 2 == 1 ? 1.0 : -1.0;
        if (f % 2 == 1) corner[f / 2] = n.max[f / 2];
        t.normal[f0 + size_t(f)] = unit_or_zero(normal_to_world * local);
        t.point[f0 + size_t(f)] = glm::vec3(m * glm::dvec4(corner, 1.0));
      }
    } else if (n.op == CsgNode::Op::kMesh) {
      // The leaf's world corners as the ray caster sees them (core/flat_scene).
      const Mesh& mesh = scene.meshes[n.mesh];
      FlatScene leaf_flat;
      append_mesh(leaf_flat, mesh, m, int32_t(f0));
      for (size_t f = 0; f < mesh.face_count(); ++f) {
        corners.clear();
        for (uint32_t c : leaf_flat.polygon(f)) corners.emplace_back(leaf_flat.positions[c]);
        t.normal[f0 + f] = unit_or_zero(newell_normal(corners));
        t.point[f0 + f] = glm::vec3(corners[0]);
        t.material[f0 + f] = n.material.value_or(o.material.value_or(mesh.face_material[f]));
      }
    }
  }
}

}  // namespace

FaceTable face_table(const Scene& scene, const FlatScene& flat) {
  FaceTable t;
  const size_t faces = scene.face_count();
  t.normal.assign(faces, glm::vec3(0.0f));
  t.point.assign(faces, glm::vec3(0.0f));
  t.material.assign(faces, 0);
  const std::vector<int32_t> first = scene.first_face_ids();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    const auto f0 = size_t(first[o]);
    switch (obj.kind) {
      case Object::Kind::kPlane: {
        // The normal goes through the inverse transpose, so it stays normal to the moved plane.
        const glm::dmat4 m(obj.transform);
        t.normal[f0] = unit_or_zero(glm::transpose(glm::inverse(glm::dmat3(m))) *
                                    glm::dvec3(obj.plane.normal));
        t.point[f0] = glm::vec3(m * glm::dvec4(glm::dvec3(obj.plane.point), 1.0));
        t.material[f0] = obj.material.value_or(0);
        break;
      }
      case Object::Kind::kSphere:
        t.material[f0] = obj.material.value_or(0);
        break;
      case Object::Kind::kCsg:
        add_csg_faces(scene, obj, f0, t);
        break;
      case Object::Kind::kMesh: {
        const Mesh& mesh = scene.meshes[obj.mesh];
        for (size_t f = 0; f < mesh.face_count(); ++f) {
          t.material[f0 + f] = obj.material.value_or(mesh.face_material[f]);
        }
        break;
      }
    }
  }
  // The mesh polygons' planes, in parallel: on big scenes this is most of the work.
  std::vector<size_t> degenerate(flat.polygons() / 4096 + 1, 0);
  tbb::parallel_for(size_t{0}, degenerate.size(), [&](size_t block) {
    std::vector<glm::dvec3> corners;
    for (size_t p = block * 4096, end = std::min(flat.polygons(), p + 4096); p < end; ++p) {
      corners.clear();
      for (uint32_t c : flat.polygon(p)) corners.emplace_back(flat.positions[c]);
      const auto f = size_t(flat.face[p]);
      t.normal[f] = unit_or_zero(newell_normal(corners));
      t.point[f] = glm::vec3(corners[0]);
      if (t.normal[f] == glm::vec3(0.0f)) ++degenerate[block];
    }
  });
  for (size_t d : degenerate) t.degenerate += d;
  return t;
}

}  // namespace vsd
