#include "core/triangle_scene.hpp"

#include "core/polygon.hpp"

namespace vsd {

namespace {

// A CSG object's faces get their planes and materials (a leaf's material, else the object's,
// else a mesh leaf's own); spheres keep a zero normal. No triangles: what is left of each face
// depends on the other leaves.
void add_csg_faces(const Scene& scene, const Object& o, int32_t first, TriangleScene& ts) {
  const glm::dmat4 world(o.transform);
  std::vector<glm::dvec3> corners;
  for (const CsgLeaf& leaf : o.csg.leaves(scene.meshes)) {
    const CsgNode& n = o.csg.nodes[leaf.node];
    const glm::dmat4 m = world * leaf.to_object;
    const auto f0 = size_t(first) + leaf.first_face;
    const uint32_t material = n.material.value_or(o.material.value_or(0));
    for (size_t f = 0; f < leaf.faces; ++f) ts.face_material[f0 + f] = material;
    if (n.op == CsgNode::Op::kBox) {
      // Face 2k + s is the slab of axis k at min (s = 0) or max (s = 1).
      const glm::dmat3 normal_to_world = glm::inverse(glm::transpose(glm::dmat3(m)));
      for (int f = 0; f < 6; ++f) {
        glm::dvec3 local(0.0), corner(n.min);
        local[f / 2] = f % 2 == 1 ? 1.0 : -1.0;
        if (f % 2 == 1) corner[f / 2] = n.max[f / 2];
        const glm::dvec3 normal = normal_to_world * local;
        const double len = glm::length(normal);
        ts.face_normal[f0 + size_t(f)] = len > 0 ? glm::vec3(normal / len) : glm::vec3(0.0f);
        ts.face_point[f0 + size_t(f)] = glm::vec3(m * glm::dvec4(corner, 1.0));
      }
    } else if (n.op == CsgNode::Op::kMesh) {
      const Mesh& mesh = scene.meshes[n.mesh];
      for (size_t f = 0; f < mesh.face_count(); ++f) {
        corners.clear();
        for (uint32_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
          corners.emplace_back(m * glm::dvec4(glm::dvec3(mesh.positions[mesh.indices[k]]), 1.0));
        }
        const glm::dvec3 normal = newell_normal(corners);
        const double len = glm::length(normal);
        ts.face_normal[f0 + f] = len > 0 ? glm::vec3(normal / len) : glm::vec3(0.0f);
        ts.face_point[f0 + f] = glm::vec3(corners[0]);
        ts.face_material[f0 + f] = n.material.value_or(o.material.value_or(mesh.face_material[f]));
      }
    }
  }
}

}  // namespace

TriangleScene flatten(const Scene& scene) {
  TriangleScene ts;
  const size_t faces = scene.face_count();
  ts.face_normal.assign(faces, glm::vec3(0.0f));
  ts.face_point.assign(faces, glm::vec3(0.0f));
  ts.face_material.assign(faces, 0);
  std::vector<glm::dvec3> corners;
  std::vector<glm::uvec3> local;
  int32_t face_id = 0;
  for (const Object& o : scene.objects) {
    if (o.kind == Object::Kind::kPlane) {
      // Its world plane, for flat shading and culling: the normal by the inverse transpose.
      const glm::dmat4 m(o.transform);
      const glm::dvec3 n = glm::transpose(glm::inverse(glm::dmat3(m))) * glm::dvec3(o.plane.normal);
      const double len = glm::length(n);
      if (len > 0) ts.face_normal[face_id] = glm::vec3(n / len);
      ts.face_point[face_id] = glm::vec3(m * glm::dvec4(glm::dvec3(o.plane.point), 1.0));
      ts.face_material[face_id] = o.material.value_or(0);
      ++face_id;
      continue;
    }
    if (o.kind == Object::Kind::kSphere) {
      ts.face_material[face_id] = o.material.value_or(0);
      ++ts.sphere_objects;
      ++face_id;
      continue;
    }
    if (o.kind == Object::Kind::kCsg) {
      add_csg_faces(scene, o, face_id, ts);
      face_id += int32_t(scene.face_count(o));
      continue;
    }
    const Mesh& mesh = scene.meshes[o.mesh];
    const glm::dmat4 m(o.transform);
    const uint32_t base = static_cast<uint32_t>(ts.positions.size());
    for (const glm::vec3& p : mesh.positions) {
      ts.positions.push_back(glm::vec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
    }
    for (size_t f = 0; f < mesh.face_count(); ++f, ++face_id) {
      const uint32_t begin = mesh.face_offsets[f], n = mesh.face_offsets[f + 1] - begin;
      corners.clear();
      for (uint32_t i = 0; i < n; ++i) {
        corners.emplace_back(ts.positions[base + mesh.indices[begin + i]]);
      }
      const glm::dvec3 normal = newell_normal(corners);
      const double len = glm::length(normal);
      if (len > 0) {
        ts.face_normal[face_id] = glm::vec3(normal / len);
      } else {
        ++ts.degenerate_faces;
      }
      ts.face_point[face_id] = glm::vec3(corners[0]);
      ts.face_material[face_id] = o.material.value_or(mesh.face_material[f]);
      local.clear();
      triangulate_polygon(corners, local);
      for (const glm::uvec3& t : local) {
        ts.triangles.emplace_back(base + mesh.indices[begin + t.x],
                                  base + mesh.indices[begin + t.y],
                                  base + mesh.indices[begin + t.z]);
        ts.tri_face.push_back(face_id);
      }
    }
  }
  return ts;
}

}  // namespace vsd
