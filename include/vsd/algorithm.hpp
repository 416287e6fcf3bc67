// Algorithms behind one interface: build once per scene (the timed "build step", if any), then
// render any number of views. Made by name from a registry; an unknown name is a vsd::Error.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/camera.hpp"
#include "vsd/frame.hpp"
#include "vsd/scene.hpp"

namespace vsd {

enum class CullMode { kNone, kBack, kFront };

// How a rasteriser stores depth internally. kFloat32: window z in [0, 1] as float; kUnorm24 and
// kUnorm16: window z as fixed point; kReversedFloat32: 1 - window z as float (near = 1), which
// spreads float precision evenly over view depth. The Frame's depth output is view-axis depth in
// every case.
enum class DepthFormat { kFloat32, kUnorm24, kUnorm16, kReversedFloat32 };

struct RenderOptions {
  CullMode cull = CullMode::kNone;
  DepthFormat depth_format = DepthFormat::kFloat32;
  int threads = 0;          // 0: every core. Results never depend on it.
  std::string explain_dir;  // non-empty: write pictures of the algorithm's inside there
  // Ray tracing (raycast only; other algorithms ignore them, and the CLI refuses them there):
  // samples x samples rays per pixel on a regular grid, box-filtered, and up to max_depth bounces
  // of mirror reflection and refraction. With either above its default the algorithm fills
  // Frame::color itself (with shadows); face ids and depth still come from the pixel-centre ray.
  int samples = 1;
  int max_depth = 0;
  // Long renders (ray tracing with samples > 1 or max_depth > 0) call this as work finishes, with
  // the steps done and the total (image rows): from any thread but never two calls at once, at
  // most every 0.1 s, and always once at the end. Empty: no reports.
  std::function<void(int done, int total)> progress;
};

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
