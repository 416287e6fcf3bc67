// Structural checks of a scene, run after every load: everything an algorithm may index or trust.
#include <cmath>
#include <string>

#include "scene/io/loaders.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string range(size_t count) {
  return count == 0 ? "(there are none)" : "(0.." + std::to_string(count - 1) + ")";
}

std::string vec_str(const glm::vec3& v) {
  // Appended piecewise: "(" + std::to_string(...) trips GCC 12's -Wrestrict (bug 105329).
  std::string s = "(";
  s += std::to_string(v.x);
  s += ", ";
  s += std::to_string(v.y);
  s += ", ";
  s += std::to_string(v.z);
  return s + ")";
}

}  // namespace

namespace io {

void validate_mesh(const Mesh& mesh, size_t material_count, const std::string& prefix) {
  auto fail = [&](const std::string& reason) { throw Error(prefix + reason); };
  const auto& off = mesh.face_offsets;
  if (off.empty() || off.front() != 0 || off.back() != mesh.indices.size()) {
    fail("face offsets do not span the " + std::to_string(mesh.indices.size()) + " indices");
  }
  if (mesh.face_material.size() != mesh.face_count()) {
    fail("has " + std::to_string(mesh.face_material.size()) + " face materials for " +
         std::to_string(mesh.face_count()) + " faces");
  }
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!finite(mesh.positions[v])) {
      fail("vertex " + std::to_string(v) + " has a non-finite coordinate " +
           vec_str(mesh.positions[v]));
    }
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    if (off[f + 1] < off[f]) fail("face offsets decrease at face " + std::to_string(f));
    if (off[f + 1] - off[f] < 3) {
      fail("face " + std::to_string(f) + " has " + std::to_string(off[f + 1] - off[f]) +
           " corners (a face needs at least 3)");
    }
    for (uint32_t k = off[f]; k < off[f + 1]; ++k) {
      if (mesh.indices[k] >= mesh.positions.size()) {
        fail("face " + std::to_string(f) + " index " + std::to_string(mesh.indices[k]) +
             " out of range " + range(mesh.positions.size()));
      }
    }
    if (mesh.face_material[f] >= material_count) {
      fail("face " + std::to_string(f) + " material " + std::to_string(mesh.face_material[f]) +
           " out of range " + range(material_count));
    }
  }
}

}  // namespace io

void validate(const Scene& scene) {
  if (scene.materials.empty()) throw Error("the scene has no materials (not even the default)");
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    const std::string name = "material " + std::to_string(i) + " '" + m.name + "': ";
    if (!finite(m.base_color)) throw Error(name + "base colour is not finite");
    if (!(m.opacity >= 0.0f && m.opacity <= 1.0f)) throw Error(name + "opacity must be in [0, 1]");
    if (!(m.reflectivity >= 0.0f && m.transmission >= 0.0f &&
          m.reflectivity + m.transmission <= 1.0f)) {
      throw Error(name + "reflectivity and transmission must be >= 0 with a sum <= 1");
    }
    if (!(m.ior >= 1.0f && std::isfinite(m.ior))) throw Error(name + "ior must be finite and >= 1");
  }
  for (size_t i = 0; i < scene.point_lights.size(); ++i) {
    const PointLight& l = scene.point_lights[i];
    if (!finite(l.position) || !finite(l.color) ||
        !(std::isfinite(l.intensity) && l.intensity >= 0)) {
      throw Error("point light " + std::to_string(i) +
                  ": position, colour and intensity must be finite (intensity >= 0)");
    }
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    io::validate_mesh(scene.meshes[i], scene.materials.size(),
                      "mesh " + std::to_string(i) + " '" + scene.meshes[i].name + "': ");
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::string name = "object " + std::to_string(i) + ": ";
    if (o.kind == Object::Kind::kMesh && o.mesh >= scene.meshes.size()) {
      throw Error(name + "mesh " + std::to_string(o.mesh) + " out of range " +
                  range(scene.meshes.size()));
    }
    if (o.kind == Object::Kind::kSphere) {
      if (!finite(o.sphere.center)) throw Error(name + "sphere centre is not finite");
      if (!(std::isfinite(o.sphere.radius) && o.sphere.radius > 0)) {
        throw Error(name + "sphere radius must be finite and > 0 (got " +
                    std::to_string(o.sphere.radius) + ")");
      }
    }
    if (o.kind == Object::Kind::kPlane &&
        (!finite(o.plane.point) || !finite(o.plane.normal) || o.plane.normal == glm::vec3(0.0f))) {
      throw Error(name + "plane point and normal must be finite, and the normal not zero");
    }
    for (int c = 0; c < 4; ++c) {
      if (!finite(glm::vec3(o.transform[c])) || !std::isfinite(o.transform[c][3])) {
        throw Error(name + "transform is not finite");
      }
    }
    if (o.material && *o.material >= scene.materials.size()) {
      throw Error(name + "material " + std::to_string(*o.material) + " out of range " +
                  range(scene.materials.size()));
    }
  }
  const DirectionalLight& l = scene.light;
  if (!finite(l.direction) || glm::length(l.direction) == 0) {
    throw Error("light direction must be finite and non-zero");
  }
  if (!finite(l.color) || !std::isfinite(l.ambient)) {
    throw Error("light colour or ambient is not finite");
  }
  if (!finite(scene.background)) throw Error("background colour is not finite");
}

}  // namespace vsd
