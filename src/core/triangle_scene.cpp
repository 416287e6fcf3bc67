#include "core/triangle_scene.hpp"

#include "core/polygon.hpp"

namespace vsd {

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
