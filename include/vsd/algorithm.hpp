// Algorithms behind one interface: build once per scene (the timed "build step", if any), then
// render any number of views. Made by name from a registry; an unknown name is a vsd::Error.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/camera.hpp"
#include "vsd/frame.hpp"
#include "vsd/options.hpp"
#include "vsd/scene.hpp"

namespace vsd {

class Algorithm {
 public:
  virtual ~Algorithm() = default;
  virtual std::string_view name() const = 0;
  // Prepares the scene (flattening, acceleration structures). Throws vsd::Error for a scene the
  // algorithm cannot take (e.g. an analytic primitive a rasteriser cannot draw).
  virtual void build(const Scene& scene) = 0;
  // Renders the built scene into `frame`, reusing its storage when the size matches (so a loop of
  // frames allocates nothing). Throws vsd::Error for a bad view.
  virtual void render(const View& view, const RenderOptions& options, Frame& frame) = 0;
  Frame render(const View& view, const RenderOptions& options) {
    Frame frame;
    render(view, options, frame);
    return frame;
  }
};

struct AlgorithmInfo {
  std::string name;
  std::string description;
};

// Every algorithm vsd has, in a stable order.
const std::vector<AlgorithmInfo>& algorithms();
// Throws vsd::Error("unknown algorithm 'x' (known: ...)").
std::unique_ptr<Algorithm> make_algorithm(std::string_view name);

}  // namespace vsd
