// The scene: meshes of planar polygons, materials, objects (mesh instances, analytic spheres and
// infinite planes, CSG solids), a directional light, point lights and a background colour.
//
// Face ids (binding, see docs/conventions.md): faces are numbered in load order — objects in the
// order Scene::objects lists them, and within a mesh in the mesh's own face order (the file's
// order). A polygon keeps one id however an algorithm splits or triangulates it. A sphere is one
// face, and so is a plane. A CSG object's faces are its leaves' faces, leaves taken depth first,
// left to right: a sphere one, a box six (-x, +x, -y, +y, -z, +z), a mesh its faces in order. The
// background is -1.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vsd/camera.hpp"
#include "vsd/export.hpp"

namespace vsd {

struct Material {
  std::string name = "default";
  glm::vec3 base_color{0.8f, 0.8f, 0.8f};  // linear RGB in [0, 1]
  float opacity = 1.0f;
  // Recursive ray tracing (raycast with max_depth > 0): the weight of the mirror reflection, the
  // weight of the refracted ray (the rest is the Lambert colour), and the index of refraction of
  // the inside (the outside is vacuum, 1).
  float reflectivity = 0.0f;
  float transmission = 0.0f;
  float ior = 1.5f;
};

// The most corners a face may have (validate() refuses more; docs/limits.md says why).
inline constexpr uint32_t kMaxFaceCorners = uint32_t(1) << 24;

// A polygon mesh: face f has the vertex indices indices[face_offsets[f] .. face_offsets[f + 1]).
// Faces are planar polygons with 3 to kMaxFaceCorners corners, kept exactly as the file gave them.
struct VSD_API Mesh {
  std::string name;  // the file it came from, or a generated name
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  std::vector<uint32_t> face_offsets{0};
  std::vector<uint32_t> face_material;  // per face: index into Scene::materials
  size_t degenerate_faces = 0;          // faces with (near) zero area, counted at load; still kept

  size_t face_count() const { return face_offsets.size() - 1; }
  size_t face_size(size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
  // Appends one polygon; returns its index within the mesh.
  uint32_t add_face(std::initializer_list<uint32_t> corners, uint32_t material = 0);
  // Every face triangulated as the algorithms triangulate it (a fan when convex, else a sweep that
  // keeps the polygon whole): three indices into `positions` per triangle, n - 2 for a face of n
  // corners, faces in order. What OcclusionCuller::render_occluders takes.
  std::vector<uint32_t> triangle_indices() const;
};

struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;
};

// An infinite plane through `point` with normal `normal` (need not be unit length, must not be
// zero); its front is the side the normal points to.
struct InfinitePlane {
  glm::vec3 point{0.0f};
  glm::vec3 normal{0.0f, 1.0f, 0.0f};
};

// A node of a CSG tree: an operation on two children, or a solid leaf.
struct CsgNode {
  enum class Op { kUnion, kIntersection, kDifference, kSphere, kBox, kMesh } op = Op::kSphere;
  // Operations: the children's indices in CsgTree::nodes (a difference is left minus right).
  uint32_t left = 0, right = 0;
  Sphere sphere;                     // kSphere
  glm::vec3 min{-1.0f}, max{1.0f};   // kBox: the corners, min < max in every coordinate
  uint32_t mesh = 0;                 // kMesh: Scene::meshes index; closed, consistently oriented
  glm::mat4 transform{1.0f};         // this node's space to its parent's (the root's: the object's)
  std::optional<uint32_t> material;  // leaves: overrides the object's material
  bool leaf() const { return op >= Op::kSphere; }
};

// A leaf met by the walk in face-id order.
struct CsgLeaf {
  uint32_t node;         // index into CsgTree::nodes
  glm::dmat4 to_object;  // the leaf's space to the object's: the transforms on the way down
  size_t first_face;     // counted from the object's first face id
  size_t faces;
};

// A CSG tree (the solid is the root's): nodes[0] is the root, every other node is the child of
// exactly one node and comes after it in the list (vsd::validate checks this).
struct VSD_API CsgTree {
  std::vector<CsgNode> nodes;
  // The leaves depth first, left to right (face-id order). Children that break the rules above
  // are not followed, so this terminates on any tree.
  std::vector<CsgLeaf> leaves(const std::vector<Mesh>& meshes) const;
};

// An object places a mesh, a sphere, a plane or a CSG solid in the world (with a transform; a
// plane's normal goes through the transform's inverse transpose).
struct Object {
  enum class Kind { kMesh, kSphere, kPlane, kCsg } kind = Kind::kMesh;
  uint32_t mesh = 0;                 // kMesh: index into Scene::meshes
  Sphere sphere;                     // kSphere
  InfinitePlane plane;               // kPlane
  CsgTree csg;                       // kCsg
  glm::mat4 transform{1.0f};         // object to world
  std::optional<uint32_t> material;  // overrides the mesh's per-face materials
  // Moves from frame to frame (scene JSON "dynamic": true). Algorithms that prepare the static
  // environment once (the BSP tree) draw dynamic objects apart, so moving one costs no rebuild
  // (Algorithm::update); the others draw them like any object.
  bool dynamic = false;
};

struct DirectionalLight {
  glm::vec3 direction{-0.4f, -1.0f, -0.6f};  // the direction light travels, world space
  glm::vec3 color{1.0f};
  float ambient = 0.15f;
};

// A point light: radiance intensity * color, falling off as 1 / distance^2.
struct PointLight {
  glm::vec3 position{0.0f};
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
};

struct VSD_API Scene {
  std::vector<Mesh> meshes;
  std::vector<Material> materials{Material{}};
  std::vector<Object> objects;
  DirectionalLight light;
  std::vector<PointLight> point_lights;  // used by recursive ray tracing only
  glm::vec3 background{0.08f, 0.09f, 0.11f};
  std::optional<Camera> camera;  // a camera the scene file asks for; flags override it

  // Number of face ids the scene uses (sum over objects; a sphere or a plane counts one), and one
  // object's.
  size_t face_count() const;
  size_t face_count(const Object& object) const;
  // First face id of each object, in object order.
  std::vector<int32_t> first_face_ids() const;
  // World-space bounds of every object but the planes (an infinite box would be no use for framing
  // a camera); empty (min > max) for an empty scene.
  Bounds bounds() const;
  // The same of one object: its transformed corners (a CSG object's leaves' boxes, a sphere's
  // box); empty for a plane.
  Bounds bounds(const Object& object) const;
  bool has(Object::Kind kind) const;
};

}  // namespace vsd
