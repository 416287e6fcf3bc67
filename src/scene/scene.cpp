#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "vsd/scene.hpp"

#include "core/polygon.hpp"
#include "vsd/error.hpp"

namespace vsd {

uint32_t Mesh::add_face(std::initializer_list<uint32_t> corners, uint32_t material) {
  indices.insert(indices.end(), corners.begin(), corners.end());
  face_offsets.push_back(static_cast<uint32_t>(indices.size()));
  face_material.push_back(material);
  return static_cast<uint32_t>(face_count() - 1);
}

std::vector<uint32_t> Mesh::triangle_indices() const {
  std::vector<uint32_t> out;
  TriangulateScratch scratch;
  for (size_t f = 0; f < face_count(); ++f) {
    const std::span<const uint32_t> c(indices.data() + face_offsets[f], face_size(f));
    for (const uint32_t v : c) {
      if (v >= positions.size()) {
        throw Error(name + ": face " + std::to_string(f) + ": index " + std::to_string(v) +
                    " past the " + std::to_string(positions.size()) + " positions");
      }
    }
    if (c.size() < 3) continue;  // no area (vsd::validate refuses such a face)
    triangulate_indexed(positions, c, scratch, [&](uint32_t a, uint32_t b, uint32_t d) {
      out.insert(out.end(), {a, b, d});
    });
  }
  return out;
}

std::vector<CsgLeaf> CsgTree::leaves(const std::vector<Mesh>& meshes) const {
  std::vector<CsgLeaf> out;
  if (nodes.empty()) return out;
  std::vector<std::pair<uint32_t, glm::dmat4>> todo{{0u, glm::dmat4(nodes[0].transform)}};
  size_t face = 0;
  while (!todo.empty()) {
    const auto [i, m] = todo.back();
    todo.pop_back();
    const CsgNode& n = nodes[i];
    if (n.leaf()) {
      const size_t count = n.op == CsgNode::Op::kSphere ? 1
                           : n.op == CsgNode::Op::kBox  ? 6
                           : n.mesh < meshes.size()     ? meshes[n.mesh].face_count()
                                                        : 0;
      out.push_back({i, m, face, count});
      face += count;
      continue;
    }
    // Right first, so the left subtree's leaves come out first.
    for (const uint32_t c : {n.right, n.left}) {
      if (c > i && c < nodes.size()) todo.emplace_back(c, m * glm::dmat4(nodes[c].transform));
    }
  }
  return out;
}

size_t Scene::face_count(const Object& o) const {
  switch (o.kind) {
    case Object::Kind::kMesh:
      return meshes[o.mesh].face_count();
    case Object::Kind::kSphere:
    case Object::Kind::kPlane:
      return 1;
    case Object::Kind::kCsg: {
      const std::vector<CsgLeaf> leaves = o.csg.leaves(meshes);
      return leaves.empty() ? 0 : leaves.back().first_face + leaves.back().faces;
    }
  }
  return 0;
}

size_t Scene::face_count() const {
  size_t n = 0;
  for (const Object& o : objects) n += face_count(o);
  return n;
}

std::vector<int32_t> Scene::first_face_ids() const {
  std::vector<int32_t> first;
  first.reserve(objects.size());
  size_t n = 0;
  for (const Object& o : objects) {
    first.push_back(static_cast<int32_t>(n));
    n += face_count(o);
  }
  return first;
}

Bounds Scene::bounds() const {
  Bounds b;
  for (const Object& o : objects) {
    const Bounds ob = bounds(o);
    if (!ob.empty()) b.add(ob.min), b.add(ob.max);
  }
  return b;
}

Bounds Scene::bounds(const Object& o) const {
  Bounds b;
  if (o.kind == Object::Kind::kPlane) return b;
  const glm::dmat4 m(o.transform);
  if (o.kind == Object::Kind::kSphere) {
    const glm::dvec3 c = glm::dvec3(m * glm::dvec4(glm::dvec3(o.sphere.center), 1.0));
    const double s = std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                               glm::length(glm::dvec3(m[2]))});
    b.add(c - glm::dvec3(o.sphere.radius * s));
    b.add(c + glm::dvec3(o.sphere.radius * s));
    return b;
  }
  if (o.kind == Object::Kind::kCsg) {
    // Every leaf's box (a loose bound of the result, which lies inside their union).
    for (const CsgLeaf& leaf : o.csg.leaves(meshes)) {
      const CsgNode& n = o.csg.nodes[leaf.node];
      const glm::dmat4 to_world = m * leaf.to_object;
      if (n.op == CsgNode::Op::kMesh) {
        if (n.mesh >= meshes.size()) continue;
        for (const glm::vec3& p : meshes[n.mesh].positions) {
          b.add(glm::dvec3(to_world * glm::dvec4(glm::dvec3(p), 1.0)));
        }
        continue;
      }
      const glm::dvec3 lo = n.op == CsgNode::Op::kBox
                                ? glm::dvec3(n.min)
                                : glm::dvec3(n.sphere.center) - double(n.sphere.radius);
      const glm::dvec3 hi = n.op == CsgNode::Op::kBox
                                ? glm::dvec3(n.max)
                                : glm::dvec3(n.sphere.center) + double(n.sphere.radius);
      for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
        b.add(glm::dvec3(to_world * glm::dvec4(corner, 1.0)));
      }
    }
    return b;
  }
  for (const glm::vec3& p : meshes[o.mesh].positions) {
    b.add(glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
  }
  return b;
}

bool Scene::has(Object::Kind kind) const {
  return std::any_of(objects.begin(), objects.end(),
                     [kind](const Object& o) { return o.kind == kind; });
}

}  // namespace vsd
