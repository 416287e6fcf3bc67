// The checks every algorithm's scene and options go through (vsd/algorithm.hpp): one place says
// what an algorithm cannot do, and which algorithms can.
#include "vsd/algorithm.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "vsd/error.hpp"

namespace vsd {

namespace {

// ", "-joined names of the algorithms whose capabilities pass `has`.
template <class Has>
std::string algorithms_that(Has&& has) {
  std::string names;
  for (const AlgorithmInfo& a : algorithms()) {
    if (has(a.capabilities)) names += (names.empty() ? "" : ", ") + a.name;
  }
  return names.empty() ? "none yet" : names;
}

struct Primitive {
  Object::Kind kind;
  bool Capabilities::*drawn;
  const char* what;
};
constexpr Primitive kPrimitives[] = {
    {Object::Kind::kSphere, &Capabilities::spheres, "an analytic sphere"},
    {Object::Kind::kPlane, &Capabilities::planes, "an infinite plane"},
    {Object::Kind::kCsg, &Capabilities::csg, "a CSG object"}};

// The switch-like options only some algorithms honour, as the CLI spells them.
struct Feature {
  bool Capabilities::*honoured;
  bool (*asked)(const RenderOptions&);
  const char* flag;
  const char* cannot;  // what the algorithm does not do
  const char* can;     // the algorithms that do it
};
constexpr Feature kFeatures[] = {
    {&Capabilities::supersampling, [](const RenderOptions& o) { return o.samples > 1; },
     "--samples", "does not supersample", "algorithms that do"},
    {&Capabilities::ray_tracing, [](const RenderOptions& o) { return o.max_depth > 0; },
     "--max-depth", "does not trace reflections and refractions", "algorithms that do"},
    {&Capabilities::vector_output, [](const RenderOptions& o) { return o.vector_output; },
     "--svg/--visible-polygons", "makes no vector output", "algorithms that do"},
    {&Capabilities::streaming_rows, [](const RenderOptions& o) { return bool(o.rows); },
     "streaming (RenderOptions::rows)", "does not stream rows", "algorithms that do"}};

// "20.0 GiB": binary units, one decimal.
std::string bytes_text(double bytes) {
  static const char* const kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024 && unit < 6) bytes /= 1024, ++unit;
  char s[48];
  std::snprintf(s, sizeof s, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, kUnits[unit]);
  return s;
}

}  // namespace

void check_frame_size(const AlgorithmInfo& info, int width, int height, uint64_t available,
                      bool streamed) {
  if (width <= 0 || height <= 0) return;
  streamed = streamed && info.capabilities.streaming_rows;
  const uint64_t pixels =
      uint64_t(width) * uint64_t(streamed ? std::min(height, info.capabilities.rows_held) : height);
  const std::string size = std::to_string(width) + "×" + std::to_string(height);
  const uint64_t per_pixel = info.capabilities.bytes_per_pixel;
  // In double: 10^12 pixels times bytes per pixel stays exact enough and cannot wrap.
  const double needed = double(pixels) * double(per_pixel);
  if (needed > double(available)) {
    const std::string held =
        streamed ? ", " + std::to_string(info.capabilities.rows_held) + " rows streamed" : "";
    throw Error(size + " needs " + bytes_text(needed) + " with " + info.name + " (" +
                std::to_string(per_pixel) + " bytes per pixel" + held + "); " +
                bytes_text(double(available)) + " is available");
  }
  constexpr uint64_t kMaxPixels = std::numeric_limits<int32_t>::max();
  if (!streamed && pixels > kMaxPixels) {
    throw Error(size + " is " + std::to_string(pixels) + " pixels; at most " +
                std::to_string(kMaxPixels) + ", the most an int32 pixel index reaches");
  }
}

void check_scene(const AlgorithmInfo& info, const Scene& scene) {
  for (const Primitive& p : kPrimitives) {
    if (info.capabilities.*p.drawn) continue;
    for (size_t o = 0; o < scene.objects.size(); ++o) {
      if (scene.objects[o].kind != p.kind) continue;
      throw Error(info.name + ": the scene has " + p.what + " (object " + std::to_string(o) +
                  "), which " + info.name + " cannot draw (algorithms that can: " +
                  algorithms_that([&](const Capabilities& c) { return c.*p.drawn; }) + ")");
    }
  }
}

void check_options(const AlgorithmInfo& info, const RenderOptions& options) {
  const Capabilities& caps = info.capabilities;
  if (options.samples < 1) {
    throw Error("--samples: must be >= 1 (got " + std::to_string(options.samples) + ")");
  }
  if (options.max_depth < 0) {
    throw Error("--max-depth: must be >= 0 (got " + std::to_string(options.max_depth) + ")");
  }
  if (options.threads < 0) {
    throw Error("--threads: must be >= 0 (got " + std::to_string(options.threads) + ")");
  }
  for (const Feature& f : kFeatures) {
    if (f.asked(options) && !(caps.*f.honoured)) {
      throw Error(std::string(f.flag) + ": " + info.name + " " + f.cannot + " (" + f.can + ": " +
                  algorithms_that([&](const Capabilities& c) { return c.*f.honoured; }) + ")");
    }
  }
  const auto& formats = caps.depth_formats;
  const bool format_ok = formats.empty() ? options.depth_format == RenderOptions{}.depth_format
                                         : std::find(formats.begin(), formats.end(),
                                                     options.depth_format) != formats.end();
  if (!format_ok) {
    const std::string name(depth_format_name(options.depth_format));
    throw Error("--depth-format " + name + ": " + info.name +
                (formats.empty() ? " keeps no depth buffer: its depth is exact"
                                 : " cannot store depth as " + name) +
                " (algorithms that can: " + algorithms_that([&](const Capabilities& c) {
                  return std::find(c.depth_formats.begin(), c.depth_formats.end(),
                                   options.depth_format) != c.depth_formats.end();
                }) +
                ")");
  }
  // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
  for (const auto& param : options.params) {
    const std::string& name = param.first;
    const std::string& value = param.second;
    const auto own = std::find_if(caps.options.begin(), caps.options.end(),
                                  [&](const AlgorithmOption& o) { return o.name == name; });
    if (own == caps.options.end()) {
      std::string known;
      for (const AlgorithmOption& o : caps.options) known += (known.empty() ? "" : ", ") + o.name;
      throw Error(
          "--option " + name + ": " + info.name + " has no such option" +
          (known.empty() ? std::string(" (it has none)") : " (its options: " + known + ")"));
    }
    if (std::find(own->choices.begin(), own->choices.end(), value) == own->choices.end()) {
      std::string choices;
      for (const std::string& c : own->choices) choices += (choices.empty() ? "" : ", ") + c;
      throw Error("--option " + name + "=" + value + ": " + info.name + "'s " + name +
                  " must be one of " + choices);
    }
  }
}

void Algorithm::build(const Scene& scene) {
  check_scene(info_, scene);
  built_ = false;
  build_scene(scene);
  built_ = true;
}

void Algorithm::update(const Scene& scene) {
  if (!built_) return build(scene);
  check_scene(info_, scene);
  built_ = false;
  update_scene(scene);
  built_ = true;
}

void Algorithm::render(const View& view, const RenderOptions& options, Frame& frame) {
  if (!built_) throw Error(info_.name + ": render called before build (or after a failed build)");
  // A frame already this size holds its memory: only a new size is checked, before the view's own
  // size limit, so a huge request is told what it would need.
  if (frame.width != view.width || frame.height != view.height || options.rows) {
    check_frame_size(info_, view.width, view.height, available_memory(), bool(options.rows));
  }
  validate(view);
  check_options(info_, options);
  render_frame(view, options, frame);
}

const std::string& Algorithm::option(const RenderOptions& options, std::string_view name) const {
  const auto given = options.params.find(std::string(name));
  if (given != options.params.end()) return given->second;
  for (const AlgorithmOption& o : info_.capabilities.options) {
    if (o.name == name) return o.default_value;
  }
  throw Error(info_.name + ": no option '" + std::string(name) + "' declared");
}

std::string_view depth_format_name(DepthFormat format) {
  switch (format) {
    case DepthFormat::kFloat32:
      return "float32";
    case DepthFormat::kUnorm24:
      return "unorm24";
    case DepthFormat::kUnorm16:
      return "unorm16";
    case DepthFormat::kReversedFloat32:
      return "reversed";
  }
  return "unknown";
}

double depth_resolution(DepthFormat format, const Camera& camera) {
  const double n = camera.near, f = camera.far, ratio = (f - n) / n;
  const bool perspective = camera.projection == Projection::kPerspective;
  // The step of the stored value where it is coarsest, relative to the value's range [0, 1].
  switch (format) {
    case DepthFormat::kFloat32:  // window z near 1: perspective crowds the far depths there
      return 0x1p-24 * (perspective ? ratio : 1.0);
    case DepthFormat::kUnorm24:
      return 0x1p-24 * ratio;
    case DepthFormat::kUnorm16:
      return 0x1p-16 * ratio;
    case DepthFormat::kReversedFloat32:  // float's relative precision, until 1 - z is subnormal
      return perspective ? 0x1p-24 * std::max(1.0, 0x1p-126 * f / n) : 0x1p-24 * ratio;
  }
  return 1.0;
}

}  // namespace vsd
