// Helpers shared by the unit tests.
#pragma once

#include <glm/gtc/matrix_transform.hpp>

#include "vsd/scene.hpp"

namespace vsd::test {

// An orthographic view in which world (x, y) at z = 0 maps to image point (x, y) in pixel units,
// y down, so tests can place vertices exactly on pixel centres and edges.
inline View pixel_view(int w, int h) {
  View v;
  v.width = w;
  v.height = h;
  v.camera.projection = Projection::kOrthographic;
  v.camera.eye = {w * 0.5, -h * 0.5, 10.0};
  v.camera.target = {w * 0.5, -h * 0.5, 0.0};
  v.camera.up = {0, 1, 0};
  v.camera.ortho = h * 0.5;
  v.camera.near = 1.0;
  v.camera.far = 100.0;
  return v;
}

// A mesh object from polygons given in image pixel coordinates (x right, y down) at depth z.
struct MeshBuilder {
  Mesh mesh;
  uint32_t vertex(double x, double y, double z = 0.0) {
    mesh.positions.emplace_back(float(x), float(-y), float(z));
    return uint32_t(mesh.positions.size() - 1);
  }
  void face(std::initializer_list<uint32_t> c) { mesh.add_face(c); }
};

inline void add_mesh_object(Scene& s, Mesh m, const glm::mat4& transform = glm::mat4(1.0f)) {
  s.meshes.push_back(std::move(m));
  Object o;
  o.mesh = uint32_t(s.meshes.size() - 1);
  o.transform = transform;
  s.objects.push_back(o);
}

}  // namespace vsd::test
