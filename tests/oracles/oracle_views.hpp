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

}  // namespace vsd
