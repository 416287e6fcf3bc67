#include <algorithm>
#include <cmath>

#include "vsd/scene.hpp"

namespace vsd {

uint32_t Mesh::add_face(std::initializer_list<uint32_t> corners, uint32_t material) {
  indices.insert(indices.end(), corners.begin(), corners.end());
  face_offsets.push_back(static_cast<uint32_t>(indices.size()));
  face_material.push_back(material);
  return static_cast<uint32_t>(face_count() - 1);
}

size_t Scene::face_count() const {
  size_t n = 0;
  for (const Object& o : objects)
    n += o.kind == Object::Kind::kMesh ? meshes[o.mesh].face_count() : 1;
  return n;
}

std::vector<int32_t> Scene::first_face_ids() const {
  std::vector<int32_t> first;
  first.reserve(objects.size());
  size_t n = 0;
  for (const Object& o : objects) {
    first.push_back(static_cast<int32_t>(n));
    n += o.kind == Object::Kind::kMesh ? meshes[o.mesh].face_count() : 1;
  }
  return first;
}

Bounds Scene::bounds() const {
  Bounds b;
  for (const Object& o : objects) {
    if (o.kind == Object::Kind::kPlane) continue;
    const glm::dmat4 m(o.transform);
    if (o.kind == Object::Kind::kSphere) {
      const glm::dvec3 c = glm::dvec3(m * glm::dvec4(glm::dvec3(o.sphere.center), 1.0));
      const double s = std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                                 glm::length(glm::dvec3(m[2]))});
      b.add(c - glm::dvec3(o.sphere.radius * s));
      b.add(c + glm::dvec3(o.sphere.radius * s));
      continue;
    }
    for (const glm::vec3& p : meshes[o.mesh].positions) {
      b.add(glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
    }
  }
  return b;
}

bool Scene::has_spheres() const {
  return std::any_of(objects.begin(), objects.end(),
                     [](const Object& o) { return o.kind == Object::Kind::kSphere; });
}

bool Scene::has_planes() const {
  return std::any_of(objects.begin(), objects.end(),
                     [](const Object& o) { return o.kind == Object::Kind::kPlane; });
}

}  // namespace vsd
