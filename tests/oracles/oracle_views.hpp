// The meshes and views the oracle tests share.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "../test_util.hpp"
#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd {

// A CGAL mesh from `make deps`' cache; a test fails (not skips) when it is missing.
inline std::string mesh_path(const std::string& name) {
  const std::string p = std::string(VSD_MESH_DIR) + "/" + name;
  if (!std::filesystem::exists(p)) ADD_FAILURE() << p << " is missing: run `make deps`";
  return p;
}

using test::framed;

// The CGAL meshes every oracle suite renders (testing::ValuesIn(kOracleMeshes)).
inline constexpr const char* kOracleMeshes[] = {"armadillo.off", "ChineseDragon-10kv.off",
                                                "bunny00.off",   "fandisk.off",
                                                "elephant.off",  "cow.off"};

// A w x h view from inside the mesh's bounds, looking through it: many faces cross the near plane
// or lie behind the eye.
inline View inside_view(const Scene& s, int w, int h) {
  View v = framed(s, w, h);
  const Bounds b = s.bounds();
  v.camera.eye = b.center() + (b.max - b.center()) * glm::dvec3(0.1, 0.3, 0.6);
  v.camera.target = b.center() - (b.max - b.center()) * glm::dvec3(0.2, 0.0, 0.5);
  v.camera.near = b.radius() * 0.02;
  v.camera.far = b.radius() * 4;
  return v;
}

}  // namespace vsd
