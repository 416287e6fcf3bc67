#include "view_flags.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd::cli {

namespace {

constexpr long long kIntMax = std::numeric_limits<int>::max();

// Parses all of `text` as a finite double; returns what is wrong, or "".
std::string parse_real(std::string_view text, double& x) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  const std::string quoted = "'" + std::string(text) + "'";
  if (ec == std::errc::result_out_of_range) return quoted + " is out of range of a double";
  if (ec != std::errc() || end != text.data() + text.size())
    return "expected a number, got " + quoted;
  if (!std::isfinite(x)) return "must be a finite number, got " + quoted;
  return "";
}

}  // namespace

CLI::Validator whole_number(long long lo, long long hi) {
  const std::string range = hi == kIntMax
                                ? ">= " + std::to_string(lo)
                                : "from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc::result_out_of_range) {
          return "'" + text + "' is out of range (expected a whole number " + range + ")";
        }
        if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) {
          return "expected a whole number " + range + ", got '" + text + "'";
        }
        return "";
      },
      "INT " + range);
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) {
        double x = 0;
        return parse_real(text, x);
      },
      "FLOAT");
}

void ViewFlags::add_to(CLI::App& app) {
  app.add_option("--width", width, "image width in pixels")
      ->check(whole_number(1, kIntMax))
      ->capture_default_str();
  app.add_option("--height", height, "image height in pixels")
      ->check(whole_number(1, kIntMax))
      ->capture_default_str();
  app.add_option("--eye", eye, "camera position X,Y,Z (default: frames the scene)");
  app.add_option("--target", target, "point the camera looks at X,Y,Z");
  app.add_option("--up", up, "camera up vector X,Y,Z");
  auto* f = app.add_option("--fovy", fovy, "perspective: vertical field of view in degrees")
                ->check(finite_number());
  auto* o = app.add_option("--ortho", ortho, "orthographic: vertical half-height in world units")
                ->check(finite_number());
  f->excludes(o);
  app.add_option("--near", near, "near plane distance along the view axis")->check(finite_number());
  app.add_option("--far", far, "far plane distance along the view axis")->check(finite_number());
  app.add_option("--cull", cull, "back-face culling: none, back or front")
      ->check(CLI::IsMember({"none", "back", "front"}))
      ->capture_default_str();
  std::vector<std::string> formats;
  for (DepthFormat d : kDepthFormats) formats.emplace_back(depth_format_name(d));
  app.add_option("--depth-format", depth_format,
                 "depth buffer storage: float32, unorm24, unorm16 or reversed (reversed-Z float32)")
      ->check(CLI::IsMember(formats))
      ->capture_default_str();
  app.add_option("--threads", threads,
                 "worker threads (default: every core; more than the cores run as every core); "
                 "results never depend on it")
      ->check(whole_number(1, kIntMax));
  app.add_option("--samples", samples,
                 "N x N samples per pixel (algorithms that supersample: see vsd algos --details)")
      ->check(whole_number(1, 16))
      ->capture_default_str();
  app.add_option("--max-depth", max_depth,
                 "bounces of mirror reflection and refraction, with shadows (ray tracing)")
      ->check(whole_number(0, 16))
      ->capture_default_str();
  app.add_option("--option", params,
                 "an algorithm's own option NAME=VALUE, repeatable (see vsd algos --details)");
  app.add_option("--allow-path", allow_paths,
                 "a folder the scene's files may refer into besides the scene's own, repeatable "
                 "(/ allows every path)");
}

glm::dvec3 parse_vec3(const std::string& flag, const std::string& text) {
  const std::string malformed = flag + ": expected three finite numbers X,Y,Z, got '" + text + "'";
  glm::dvec3 v;
  size_t begin = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = i < 2 ? text.find(',', begin) : text.size();
    if (comma == std::string::npos || (i == 2 && text.find(',', begin) != std::string::npos)) {
      throw Error(malformed);
    }
    std::string_view part(text.data() + begin, comma - begin);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    const std::string wrong = parse_real(part, v[i]);
    if (!wrong.empty()) {
      throw Error(wrong.find("out of range") != std::string::npos ? flag + ": " + wrong
                                                                  : malformed);
    }
    begin = comma + 1;
  }
  return v;
}

namespace {

// Near and far that hug the scene's bounds as seen from this camera.
void fit_depth_range(const Bounds& b, Camera& c, bool keep_near, bool keep_far) {
  const glm::dvec3 fwd = camera_basis(c).forward;
  // Without a direction (eye = target) there is nothing to fit: vsd::validate names the cause.
  if (b.empty() || !(glm::length(fwd) > 0.5)) return;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 p(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                       i & 4 ? b.max.z : b.min.z);
    const double d = glm::dot(p - c.eye, fwd);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  // Margins relative to the bounds, so that near and far are the same at every scale.
  const double size = std::max(b.radius(), 0x1p-1000);
  const double span = std::max(hi - lo, size * 1e-9);
  if (!keep_far) c.far = std::max(hi + 0.02 * span, size * 1e-6);
  if (!keep_near) c.near = std::max(lo - 0.02 * span, c.far * 1e-4);
}

}  // namespace

View ViewFlags::view(const Scene& scene) const {
  View v;
  v.width = width;
  v.height = height;
  const double aspect = double(width) / height;
  const Bounds bounds = scene.bounds();
  Camera& c = v.camera;
  // The automatic camera frames the bounds through the lens the flags ask for.
  Camera lens;
  if (fovy) lens.fovy = *fovy;
  if (ortho) lens.projection = Projection::kOrthographic;
  c = scene.camera ? *scene.camera : frame_bounds(bounds, aspect, lens);
  const bool moved = !eye.empty() || !target.empty() || !up.empty();
  if (!eye.empty()) c.eye = parse_vec3("--eye", eye);
  if (!target.empty()) c.target = parse_vec3("--target", target);
  if (!up.empty()) c.up = parse_vec3("--up", up);
  if (fovy) c.projection = Projection::kPerspective, c.fovy = *fovy;
  if (ortho) c.projection = Projection::kOrthographic, c.ortho = *ortho;
  if (moved && !scene.camera) fit_depth_range(bounds, c, false, false);
  if (near) c.near = *near;
  if (far) c.far = *far;
  if (near && !far && c.far <= c.near) fit_depth_range(bounds, c, true, false);
  validate(v);  // in the camera's words, named as the flags are: "camera: fovy must be in ..."
  return v;
}

RenderOptions ViewFlags::options() const {
  RenderOptions o;
  o.cull =
      cull == "back" ? CullMode::kBack : (cull == "front" ? CullMode::kFront : CullMode::kNone);
  for (DepthFormat f : kDepthFormats) {
    if (depth_format == depth_format_name(f)) o.depth_format = f;
  }
  o.threads = threads;
  o.samples = samples;
  o.max_depth = max_depth;
  for (const std::string& p : params) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw Error("--option: expected NAME=VALUE, got '" + p + "'");
    }
    o.params[p.substr(0, eq)] = p.substr(eq + 1);
  }
  return o;
}

Scene ViewFlags::load_scene_or_default(const std::string& path) const {
  LoadOptions options;
  options.allowed_folders = allow_paths;
  return path.empty() ? default_scene() : load_scene(path, options);
}

}  // namespace vsd::cli
