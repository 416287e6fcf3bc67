// Structural checks of a scene, run after every load: everything an algorithm may index or trust.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/finite.hpp"
#include "scene/io/loaders.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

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

const char* op_name(CsgNode::Op op) {
  switch (op) {
    case CsgNode::Op::kUnion:
      return "union";
    case CsgNode::Op::kIntersection:
      return "intersection";
    case CsgNode::Op::kDifference:
      return "difference";
    case CsgNode::Op::kSphere:
      return "sphere";
    case CsgNode::Op::kBox:
      return "box";
    case CsgNode::Op::kMesh:
      return "mesh";
  }
  return nullptr;
}

// The tree's shape (parents first, each node the child of one node) and every leaf's numbers.
// `closed` caches io::closed_mesh_problem() per mesh.
void validate_csg(const Scene& scene, const CsgTree& csg, const std::string& object,
                  std::vector<std::optional<std::string>>& closed) {
  const std::vector<CsgNode>& nodes = csg.nodes;
  if (nodes.empty()) throw Error(object + "csg tree has no nodes");
  std::vector<int64_t> parent(nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const CsgNode& n = nodes[i];
    const char* op = op_name(n.op);
    if (op == nullptr) {
      throw Error(object + "csg node " + std::to_string(i) + ": unknown operation " +
                  std::to_string(static_cast<int>(n.op)));
    }
    std::string name = object + "csg node " + std::to_string(i) + " (" + op;
    if (n.op == CsgNode::Op::kMesh && n.mesh < scene.meshes.size()) {
      name += ' ';  // appended piecewise for GCC 12's -Wrestrict (bug 105329), as vec_str is
      name += std::to_string(n.mesh) + " '" + scene.meshes[n.mesh].name + "'";
    }
    name += "): ";
    if (!finite(n.transform)) throw Error(name + "transform is not finite");
    if (glm::determinant(glm::dmat4(n.transform)) == 0) throw Error(name + "transform is singular");
    if (!n.leaf()) {
      if (n.material) throw Error(name + "only leaves have a material");
      for (const uint32_t c : {n.left, n.right}) {
        if (c <= i || c >= nodes.size()) {
          throw Error(name + "child " + std::to_string(c) +
                      " must be a later node (parents come first; nodes " + range(nodes.size()) +
                      ")");
        }
        if (parent[c] >= 0) {
          throw Error(name + "node " + std::to_string(c) + " is already the child of node " +
                      std::to_string(parent[c]) + " (a tree shares no nodes)");
        }
        parent[c] = int64_t(i);
      }
      continue;
    }
    if (n.material && *n.material >= scene.materials.size()) {
      throw Error(name + "material " + std::to_string(*n.material) + " out of range " +
                  range(scene.materials.size()));
    }
    switch (n.op) {
      case CsgNode::Op::kSphere:
        if (!finite(n.sphere.center)) throw Error(name + "centre is not finite");
        if (!(std::isfinite(n.sphere.radius) && n.sphere.radius > 0)) {
          throw Error(name + "radius must be finite and > 0 (got " +
                      std::to_string(n.sphere.radius) + ")");
        }
        break;
      case CsgNode::Op::kBox:
        if (!finite(n.min) || !finite(n.max)) throw Error(name + "a corner is not finite");
        if (!(n.min.x < n.max.x && n.min.y < n.max.y && n.min.z < n.max.z)) {
          throw Error(name + "min " + vec_str(n.min) + " must be below max " + vec_str(n.max) +
                      " in every coordinate");
        }
        break;
      default:  // kMesh
        if (n.mesh >= scene.meshes.size()) {
          throw Error(name + "mesh " + std::to_string(n.mesh) + " out of range " +
                      range(scene.meshes.size()));
        }
        if (!closed[n.mesh]) closed[n.mesh] = io::closed_mesh_problem(scene.meshes[n.mesh]);
        if (!closed[n.mesh]->empty()) throw Error(name + *closed[n.mesh]);
        break;
    }
  }
  for (size_t i = 1; i < nodes.size(); ++i) {
    if (parent[i] < 0) {
      throw Error(object + "csg node " + std::to_string(i) + " is not reachable from the root");
    }
  }
}

}  // namespace

namespace io {

std::string closed_mesh_problem(const Mesh& mesh) {
  std::unordered_map<uint64_t, uint32_t> face_of;  // directed edge a -> b: the face using it
  auto key = [](uint32_t a, uint32_t b) { return uint64_t(a) << 32 | b; };
  auto edge = [](uint32_t a, uint32_t b) { return std::to_string(a) + "->" + std::to_string(b); };
  if (mesh.face_count() == 0) return "has no faces";
  for (uint32_t pass = 0; pass < 2; ++pass) {
    for (uint32_t f = 0; f < mesh.face_count(); ++f) {
      const uint32_t begin = mesh.face_offsets[f], n = mesh.face_offsets[f + 1] - begin;
      for (uint32_t k = 0; k < n; ++k) {
        const uint32_t a = mesh.indices[begin + k], b = mesh.indices[begin + (k + 1) % n];
        if (pass == 0) {
          if (a == b) {
            return "face " + std::to_string(f) + " repeats corner " + std::to_string(a) +
                   " (a zero-length edge)";
          }
          const auto [it, fresh] = face_of.try_emplace(key(a, b), f);
          if (!fresh) {
            return "edge " + edge(a, b) + " is in faces " + std::to_string(it->second) + " and " +
                   std::to_string(f) + " the same way round (inconsistent orientation)";
          }
        } else if (!face_of.contains(key(b, a))) {
          return "edge " + edge(a, b) + " of face " + std::to_string(f) + " has no opposite " +
                 edge(b, a) + " (the mesh is not closed)";
        }
      }
    }
  }
  return "";
}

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
    if (off[f + 1] - off[f] > kMaxFaceCorners) {
      fail("face " + std::to_string(f) + " has " + std::to_string(off[f + 1] - off[f]) +
           " corners (at most " + std::to_string(kMaxFaceCorners) + ", see docs/limits.md)");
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
  std::vector<std::optional<std::string>> closed(scene.meshes.size());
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
    if (o.kind == Object::Kind::kCsg) validate_csg(scene, o.csg, name, closed);
    if (!finite(o.transform)) throw Error(name + "transform is not finite");
    if (o.material && *o.material >= scene.materials.size()) {
      throw Error(name + "material " + std::to_string(*o.material) + " out of range " +
                  range(scene.materials.size()));
    }
  }
  // Face ids are int32 (-1 is the background); objects that share a mesh count once each.
  if (scene.face_count() > size_t{std::numeric_limits<int32_t>::max()}) {
    throw Error(
        "the scene has " + std::to_string(scene.face_count()) +
        " faces (every object's, shared meshes counted per object); face ids allow at most " +
        std::to_string(std::numeric_limits<int32_t>::max()));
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
