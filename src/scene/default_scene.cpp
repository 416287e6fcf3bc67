// The built-in default scene: what hidden-surface removal is about in one picture — two boxes that
// interpenetrate, a sheet piercing them, three sticks in a cyclic overlap that no depth order can
// draw, a ground plane under everything and, when CGAL's meshes are installed, the Stanford
// armadillo.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <glm/gtc/matrix_transform.hpp>

#include "vsd/io.hpp"

namespace vsd {

namespace {

uint32_t add_material(Scene& s, const char* name, glm::vec3 color) {
  s.materials.push_back({name, color, 1.0f});
  return static_cast<uint32_t>(s.materials.size() - 1);
}

uint32_t add_mesh(Scene& s, Mesh m) {
  s.meshes.push_back(std::move(m));
  return static_cast<uint32_t>(s.meshes.size() - 1);
}

void add_object(Scene& s, uint32_t mesh, const glm::mat4& transform, uint32_t material) {
  Object o;
  o.mesh = mesh;
  o.transform = transform;
  o.material = material;
  s.objects.push_back(o);
}

// The cube [-1, 1]^3 as six outward-facing (counter-clockwise from outside) quads.
Mesh unit_cube() {
  Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 4 ? 1 : -1, i & 2 ? 1 : -1, i & 1 ? 1 : -1);
  m.add_face({0, 1, 3, 2});  // -x
  m.add_face({4, 6, 7, 5});  // +x
  m.add_face({0, 4, 5, 1});  // -y
  m.add_face({2, 3, 7, 6});  // +y
  m.add_face({0, 2, 6, 4});  // -z
  m.add_face({1, 5, 7, 3});  // +z
  return m;
}

// The square [-1, 1]^2 in the xz plane, facing +y.
Mesh unit_square() {
  Mesh m;
  m.name = "square";
  m.positions = {{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}};
  m.add_face({0, 1, 2, 3});
  return m;
}

std::string mesh_dir() {
  if (const char* env = std::getenv("VSD_MESH_DIR")) return env;
  return VSD_DEFAULT_MESH_DIR;
}

glm::mat4 place(glm::vec3 at, float yaw_deg, glm::vec3 half) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), at);
  m = glm::rotate(m, glm::radians(yaw_deg), glm::vec3(0, 1, 0));
  return glm::scale(m, half);
}

}  // namespace

Scene default_scene() {
  Scene s;
  s.materials.clear();
  const uint32_t ground = add_material(s, "ground", {0.55f, 0.57f, 0.52f});
  const uint32_t orange = add_material(s, "orange", {0.95f, 0.45f, 0.12f});
  const uint32_t blue = add_material(s, "blue", {0.20f, 0.42f, 0.85f});
  const uint32_t teal = add_material(s, "teal", {0.15f, 0.70f, 0.62f});
  const uint32_t sticks[3] = {add_material(s, "red", {0.85f, 0.15f, 0.15f}),
                              add_material(s, "green", {0.25f, 0.75f, 0.25f}),
                              add_material(s, "yellow", {0.95f, 0.85f, 0.20f})};
  const uint32_t ivory = add_material(s, "ivory", {0.92f, 0.88f, 0.78f});

  const uint32_t cube = add_mesh(s, unit_cube());
  const uint32_t square = add_mesh(s, unit_square());

  add_object(s, square, glm::scale(glm::mat4(1.0f), glm::vec3(3.6f, 1.0f, 3.6f)), ground);
  // Two boxes that pass through each other, and a tilted sheet through both.
  add_object(s, cube, place({-1.7f, 0.8f, 0.7f}, 25.0f, {1.0f, 0.8f, 1.0f}), orange);
  add_object(s, cube, place({-0.8f, 1.1f, 1.3f}, -20.0f, {0.55f, 1.1f, 0.55f}), blue);
  glm::mat4 sheet = glm::translate(glm::mat4(1.0f), glm::vec3(-1.3f, 1.0f, 1.0f));
  sheet = glm::rotate(sheet, glm::radians(35.0f), glm::vec3(1, 0, 0.3f));
  add_object(s, square, glm::scale(sheet, glm::vec3(1.6f, 1.0f, 0.9f)), teal);
  // Three sticks, each lying over the next and under the previous: a visibility cycle.
  for (int i = 0; i < 3; ++i) {
    const float phi = glm::radians(120.0f * float(i));
    const glm::vec3 centre(1.5f + 0.55f * std::cos(phi), 0.9f, 1.1f + 0.55f * std::sin(phi));
    glm::mat4 m = glm::translate(glm::mat4(1.0f), centre);
    m = glm::rotate(m, -phi, glm::vec3(0, 1, 0));  // long axis along the ring's tangent
    m = glm::rotate(m, glm::radians(12.0f), glm::vec3(1, 0, 0));  // rising along the long axis
    add_object(s, cube, glm::scale(m, glm::vec3(0.16f, 0.06f, 1.5f)), sticks[i]);
  }
  // A real mesh, standing on the ground behind the boxes, when CGAL's meshes are there.
  const std::string armadillo = mesh_dir() + "/armadillo.off";
  if (std::filesystem::exists(armadillo)) {
    Mesh m = load_mesh(armadillo, s.materials);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const float scale = 2.6f / (hi.y - lo.y);
    glm::mat4 t = glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.0f, -1.3f));
    t = glm::rotate(t, glm::radians(180.0f), glm::vec3(0, 1, 0));
    t = glm::scale(t, glm::vec3(scale));
    t = glm::translate(t, -glm::vec3((lo.x + hi.x) * 0.5f, lo.y, (lo.z + hi.z) * 0.5f));
    add_object(s, add_mesh(s, std::move(m)), t, ivory);
  }
  return s;
}

}  // namespace vsd
