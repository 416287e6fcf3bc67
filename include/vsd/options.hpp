// How to render a view: the options every algorithm takes (culling, threads, explain pictures,
// progress), the ones only some take (depth formats, supersampling, ray tracing, vector output:
// an algorithm's vsd::Capabilities say which, and it refuses the others) and an algorithm's
// options of its own, by name.
#pragma once

#include <functional>
#include <map>
#include <span>
#include <string>

namespace vsd {

enum class CullMode { kNone, kBack, kFront };

// How a rasteriser stores depth internally. kFloat32: window z in [0, 1] as float; kUnorm24 and
// kUnorm16: window z as fixed point; kReversedFloat32: 1 - window z as float (near = 1), which
// spreads float precision evenly over view depth. The Frame's depth output is view-axis depth in
// every case.
enum class DepthFormat { kFloat32, kUnorm24, kUnorm16, kReversedFloat32 };
// Every depth format, in the order the CLI lists them.
inline constexpr DepthFormat kDepthFormats[] = {DepthFormat::kFloat32, DepthFormat::kUnorm24,
                                                DepthFormat::kUnorm16,
                                                DepthFormat::kReversedFloat32};

// One finished row of a streamed frame (RenderOptions::rows).
struct FrameRow {
  int y = 0;                      // the row, 0 at the top
  std::span<const int32_t> face;  // width face ids, -1 for background
  std::span<const float> depth;   // width view-axis depths, +inf for background
};

struct RenderOptions {
  CullMode cull = CullMode::kNone;
  // Reversed-Z by default: it gives the ray caster's ids at any near / far
  // (docs/algorithms/zbuffer.md).
  DepthFormat depth_format = DepthFormat::kReversedFloat32;
  int threads = 0;          // 0: every core. Results never depend on it.
  std::string explain_dir;  // non-empty: write pictures of the algorithm's inside there
  // Statistics that keep a count per pixel (the z-buffer's depth_complexity_max): they cost time
  // in the inner loop, so they are made only when asked (the CLI's --stats), or for an explain
  // picture that shows them; the other statistics are always there.
  bool pixel_counts = false;
  int explain_row = -1;     // the row a scan-line explain describes (-1: the middle one)
  // Ray tracing (Capabilities::supersampling and ray_tracing; raycast): samples x samples rays per
  // pixel on a regular grid, box-filtered, and up to max_depth bounces of mirror reflection and
  // refraction. With either above its default the algorithm fills Frame::color itself (with
  // shadows); face ids and depth still come from the pixel-centre ray.
  int samples = 1;
  int max_depth = 0;
  // Fill Frame::polygons with what is visible as polygons in drawing order
  // (Capabilities::vector_output).
  bool vector_output = false;
  // The algorithm's own options (Capabilities::options) by name; absent ones take their default.
  std::map<std::string, std::string> params;
  // Long renders call this as work finishes, with the steps done and the total: from any thread
  // but never two calls at once, at most every 0.1 s, and always once at the end. Empty: no
  // reports.
  std::function<void(int done, int total)> progress;
  // Streaming (Capabilities::streaming_rows): each finished row is handed here, top to bottom,
  // instead of being kept; the frame gets its size and statistics but no pixels, so memory stays
  // proportional to the width and the scene, not the pixel count. Called in row order, one call
  // at a time (from any thread); what it throws ends the render and comes out of it.
  std::function<void(const FrameRow&)> rows;
};

}  // namespace vsd
