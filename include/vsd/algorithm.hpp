// Algorithms behind one interface: build once per scene (the timed "build step", if any), then
// render any number of views. Made by name from a registry; an unknown name is a vsd::Error.
//
// Each algorithm declares its Capabilities: what it can draw (analytic primitives), which of the
// options only some algorithms take it honours (depth formats, supersampling, ray tracing, vector
// output) and its options of its own. Algorithm::build and Algorithm::render check every scene and
// every call against them in one place, so an algorithm never silently ignores what it was asked
// for; the CLI and `vsd algos` read the same declarations.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/camera.hpp"
#include "vsd/export.hpp"
#include "vsd/frame.hpp"
#include "vsd/options.hpp"
#include "vsd/scene.hpp"

namespace vsd {

// An option of one algorithm's own: RenderOptions::params[name], one of `choices`.
struct AlgorithmOption {
  std::string name;
  std::string description;
  std::vector<std::string> choices;
  std::string default_value;
};

struct Capabilities {
  // Analytic primitives it draws (every algorithm draws polygon meshes).
  bool spheres = false, planes = false, csg = false;
  // The formats it can store depth in (RenderOptions::depth_format); empty: it keeps no depth
  // buffer and takes only the default.
  std::vector<DepthFormat> depth_formats;
  bool supersampling = false;   // RenderOptions::samples > 1
  bool ray_tracing = false;     // RenderOptions::max_depth > 0 (reflection, refraction, shadows)
  bool vector_output = false;   // RenderOptions::vector_output: fills Frame::polygons
  bool transparency = false;    // composites materials with opacity < 1 (others draw them opaque)
  bool streaming_rows = false;  // RenderOptions::rows: hands each row over, top to bottom
  std::vector<AlgorithmOption> options;
  // Memory a frame takes per pixel: the Frame's face ids, depth and colour (12 bytes) plus the
  // algorithm's own per-pixel buffers (check_frame_size).
  uint64_t bytes_per_pixel = 12;
  // Streaming: the most rows a streamed frame (RenderOptions::rows) holds at once; its memory is
  // checked as that many rows of the width.
  int rows_held = 0;
};

struct AlgorithmInfo {
  std::string name;
  std::string description;
  Capabilities capabilities;
};

// Every algorithm vsd has, in a stable order.
VSD_API const std::vector<AlgorithmInfo>& algorithms();
// Throws vsd::Error("unknown algorithm 'x' (known: ...)").
VSD_API const AlgorithmInfo& algorithm_info(std::string_view name);

// Throw vsd::Error with one line naming what the algorithm cannot do and the algorithms that can:
// an object of the scene it cannot draw; an option it does not honour (named as the CLI spells
// it: --samples, --max-depth, --depth-format, --svg / --visible-polygons, --option NAME=VALUE).
VSD_API void check_scene(const AlgorithmInfo& info, const Scene& scene);
VSD_API void check_options(const AlgorithmInfo& info, const RenderOptions& options);

// Bytes of memory this process can still take: MemAvailable in /proc/meminfo (else the free
// physical pages), less where a cgroup (v2) limit leaves less.
VSD_API uint64_t available_memory();
// Throws vsd::Error, before anything is allocated, for a width x height frame that needs more
// memory than is available (width x height x Capabilities::bytes_per_pixel): "32768×32768 needs
// 20.0 GiB with zbuffer (20 bytes per pixel); 11.3 GiB is available"; or that has more pixels than
// int32 indices reach. Algorithm::render calls it; sizes <= 0 are left to vsd::validate.
// A streamed frame (`streamed`: RenderOptions::rows) is checked as Capabilities::rows_held rows,
// and has no int32 pixel-index limit.
VSD_API void check_frame_size(const AlgorithmInfo& info, int width, int height,
                              uint64_t available = available_memory(), bool streamed = false);

class VSD_API Algorithm {
 public:
  virtual ~Algorithm() = default;
  Algorithm(const Algorithm&) = delete;
  Algorithm& operator=(const Algorithm&) = delete;

  const AlgorithmInfo& info() const { return info_; }
  std::string_view name() const { return info_.name; }

  // Prepares the scene (flattening, acceleration structures). Throws vsd::Error for a scene the
  // algorithm cannot take (check_scene).
  void build(const Scene& scene);
  // Brings the build up to date with `scene`: the built scene, edited (typically its dynamic
  // objects moved, Object::dynamic). An algorithm that prepares the static environment once (the
  // BSP tree) redoes only the dynamic objects when nothing static changed; the others, and any
  // algorithm before its first build, build again. The frames are those build(scene) would give.
  void update(const Scene& scene);
  // Renders the built scene into `frame`, reusing its storage when the size matches (so a loop of
  // frames allocates nothing). Throws vsd::Error for a frame too large (check_frame_size), a bad
  // view (vsd::validate), options the algorithm does not honour (check_options), or when nothing
  // was built.
  void render(const View& view, const RenderOptions& options, Frame& frame);
  Frame render(const View& view, const RenderOptions& options) {
    Frame frame;
    render(view, options, frame);
    return frame;
  }

 protected:
  explicit Algorithm(const AlgorithmInfo& info) : info_(info) {}
  // The value of one of the algorithm's own options: RenderOptions::params, else its default.
  const std::string& option(const RenderOptions& options, std::string_view name) const;

 private:
  // What an algorithm implements; called only after the checks above passed.
  virtual void build_scene(const Scene& scene) = 0;
  virtual void update_scene(const Scene& scene) { build_scene(scene); }
  virtual void render_frame(const View& view, const RenderOptions& options, Frame& frame) = 0;

  const AlgorithmInfo& info_;
  bool built_ = false;
};

// Throws vsd::Error("unknown algorithm 'x' (known: ...)").
VSD_API std::unique_ptr<Algorithm> make_algorithm(std::string_view name);

// The name the CLI gives a depth format: float32, unorm24, unorm16, reversed.
VSD_API std::string_view depth_format_name(DepthFormat format);

// The depth precision of a format for a camera's near and far: the smallest relative difference
// of view-axis depth it separates at the worst depth between near and far (at far for window z
// in perspective, 2^-24 (f - n) / n in float32 and unorm24; about 2^-24 everywhere for reversed-Z
// in perspective). A rasteriser whose format's resolution is above kDepthResolutionLimit sets
// the statistic depth_precision_low to 1 (the CLI warns, naming the formats that would do).
VSD_API double depth_resolution(DepthFormat format, const Camera& camera);
inline constexpr double kDepthResolutionLimit = 1e-3;  // depths 0.1% apart are told apart

}  // namespace vsd
