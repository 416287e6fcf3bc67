// Helpers shared by the unit tests.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/scene.hpp"

// Defined when the tests run under AddressSanitizer (gcc's and clang's ways of saying so).
#if defined(__SANITIZE_ADDRESS__)
#define VSD_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VSD_UNDER_ASAN 1
#endif
#endif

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

// The message of the vsd::Error that `f` throws ("" and a failure if it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const vsd::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a vsd::Error";
  return "";
}

inline void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos)
      << "message: " << message << "\nexpected to contain: " << part;
}

// A fresh folder per test, removed afterwards, and a way to write files into it.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("vsd_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `text` to `name` (which may name subfolders) in the folder.
  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  std::filesystem::path dir_;
};

// The box [lo, hi] as a closed mesh of outward quads (counter-clockwise seen from outside), faces
// in a CSG box leaf's order: -x, +x, -y, +y, -z, +z.
inline Mesh box_mesh(glm::vec3 lo = glm::vec3(-1), glm::vec3 hi = glm::vec3(1)) {
  Mesh m;
  m.name = "cube";
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  }
  m.add_face({0, 4, 6, 2});
  m.add_face({1, 3, 7, 5});
  m.add_face({0, 1, 5, 4});
  m.add_face({2, 6, 7, 3});
  m.add_face({0, 2, 3, 1});
  m.add_face({4, 5, 7, 6});
  return m;
}

// A w x h view whose camera frames the scene's bounds.
// The default scene without the real mesh it gains when CGAL's meshes are there (its first seven
// objects: the ground, the interpenetrating boxes and sheet, the cycle of sticks): the same
// adversarial cases at a small fraction of the faces, for tests that render it many times.
inline Scene small_default_scene() {
  Scene s = default_scene();
  if (s.objects.size() > 7) s.objects.resize(7);
  return s;
}

// Of the pixels covered in either frame, the share with the same face id in both.
inline double face_agreement(const Frame& a, const Frame& b) {
  size_t either = 0, same = 0;
  for (size_t p = 0; p < a.face.size(); ++p) {
    if (a.face[p] < 0 && b.face[p] < 0) continue;
    ++either;
    same += a.face[p] == b.face[p];
  }
  return either ? double(same) / double(either) : 1.0;
}

inline View framed(const Scene& s, int w, int h) {
  View v;
  v.width = w;
  v.height = h;
  v.camera = frame_bounds(s.bounds(), double(w) / h);
  return v;
}

// The frame the named algorithm renders of the scene, built for it.
inline Frame render_with(std::string_view algo, const Scene& s, const View& v,
                         const RenderOptions& o = {}) {
  auto a = make_algorithm(algo);
  a->build(s);
  return a->render(v, o);
}

// The view-axis depth range of each face id's corners under `camera` (faces of objects other than
// meshes: unbounded).
inline std::vector<std::pair<double, double>> face_depth_ranges(const Scene& s,
                                                                const Camera& camera) {
  std::vector<std::pair<double, double>> r;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Object& o : s.objects) {
    if (o.kind != Object::Kind::kMesh) {
      r.resize(r.size() + s.face_count(o), {-kInf, kInf});
      continue;
    }
    const Mesh& m = s.meshes[o.mesh];
    const glm::dmat4 to_world(o.transform);
    for (size_t f = 0; f < m.face_count(); ++f) {
      double lo = kInf, hi = -kInf;
      for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) {
        const glm::dvec3 p(to_world * glm::dvec4(glm::dvec3(m.positions[m.indices[k]]), 1.0));
        lo = std::min(lo, view_depth(camera, p));
        hi = std::max(hi, view_depth(camera, p));
      }
      r.emplace_back(lo, hi);
    }
  }
  return r;
}

// Three long quads, each over the next and under the previous (no depth order of whole polygons
// exists), plus two quads crossing along a line (faces 3 and 4), and a close-up view of them.
inline Scene cycle_and_crossing_quads() {
  Scene s;
  Mesh m;
  auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const uint32_t i = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {a, b, c, d});
    m.add_face({i, i + 1, i + 2, i + 3});
  };
  for (int k = 0; k < 3; ++k) {
    const glm::mat4 r =
        glm::rotate(glm::mat4(1.0f), glm::radians(120.0f * float(k)), glm::vec3(0, 0, 1));
    auto p = [&](float x, float y, float z) { return glm::vec3(r * glm::vec4(x, y, z, 1.0f)); };
    // Runs along x from z = +0.3 (over) to z = -0.3 (under), offset from the centre.
    quad(p(-2, 0.4f, 0.3f), p(2, 0.4f, -0.3f), p(2, 0.9f, -0.3f), p(-2, 0.9f, 0.3f));
  }
  quad({-3, -3, -1}, {3, -3, 1}, {3, -2, 1}, {-3, -2, -1});
  quad({-3, -3, 1}, {3, -3, -1}, {3, -2, -1}, {-3, -2, 1});
  s.meshes.push_back(m);
  s.objects.push_back(Object{});
  return s;
}

inline View cycle_and_crossing_view(int w, int h) {
  View v;
  v.width = w;
  v.height = h;
  v.camera.eye = {0.2, 0.1, 8};
  v.camera.target = {0, -0.5, 0};
  v.camera.fovy = 50;
  v.camera.near = 1;
  v.camera.far = 20;
  return v;
}

}  // namespace vsd::test
