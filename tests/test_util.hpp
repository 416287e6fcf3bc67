// Helpers shared by the unit tests.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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

  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  std::filesystem::path dir_;
};

}  // namespace vsd::test
