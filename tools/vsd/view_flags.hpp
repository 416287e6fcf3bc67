// Flags shared by `vsd render` and `vsd bench`: the view (size and camera) and how to render.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "vsd/algorithm.hpp"
#include "vsd/camera.hpp"
#include "vsd/scene.hpp"

namespace vsd::cli {

struct ViewFlags {
  int width = 960, height = 720;
  std::string eye, target, up;  // "X,Y,Z"
  std::optional<double> fovy, ortho, near, far;
  std::string cull = "none";
  std::string depth_format = "float32";
  int threads = 0;
  int samples = 1, max_depth = 0;
  std::vector<std::string> params;  // NAME=VALUE
  std::vector<std::string> allow_paths;

  void add_to(CLI::App& app);
  // The view for `scene`: its own camera if it has one, else one that frames its bounds; then every
  // flag given overrides. Throws vsd::Error naming the bad flag.
  View view(const Scene& scene) const;
  // The render options the flags give. Throws vsd::Error for a malformed --option.
  RenderOptions options() const;
  // Loads SCENE (a mesh file or scene JSON) with the folders --allow-path allows, or the built-in
  // default scene when `path` is empty.
  Scene load_scene_or_default(const std::string& path) const;
};

// Parses "X,Y,Z" into a vector; throws vsd::Error("--flag: ...") if malformed or not finite.
glm::dvec3 parse_vec3(const std::string& flag, const std::string& text);

}  // namespace vsd::cli
