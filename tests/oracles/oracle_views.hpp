// The meshes and views the oracle tests share.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd {

// A CGAL mesh from `make deps`' cache; a test fails (not skips) when it is missing.
inline std::string mesh_path(const std::string& name) {
  const std::string p = std::string(VSD_MESH_DIR) + "/" + name;
  if (!std::filesystem::exists(p)) ADD_FAILURE() << p << " is missing: run `make deps`";
  return p;
}

// A w x h view whose camera frames the scene's bounds.
inline View framed(const Scene& s, int w, int h) {
  View v;
  v.width = w;
  v.height = h;
  v.camera = frame_bounds(s.bounds(), double(w) / h);
  return v;
}

}  // namespace vsd
