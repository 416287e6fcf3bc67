#include "view_flags.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd::cli {

void ViewFlags::add_to(CLI::App& app) {
  app.add_option("--width", width, "image width in pixels")->capture_default_str();
  app.add_option("--height", height, "image height in pixels")->capture_default_str();
  app.add_option("--eye", eye, "camera position X,Y,Z (default: frames the scene)");
  app.add_option("--target", target, "point the camera looks at X,Y,Z");
  app.add_option("--up", up, "camera up vector X,Y,Z");
  auto* f = app.add_option("--fovy", fovy, "perspective: vertical field of view in degrees");
  auto* o = app.add_option("--ortho", ortho, "orthographic: vertical half-height in world units");
  f->excludes(o);
  app.add_option("--near", near, "near plane distance along the view axis");
  app.add_option("--far", far, "far plane distance along the view axis");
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
                 "worker threads (default: every core); results never depend on it")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--samples", samples,
                 "N x N samples per pixel (algorithms that supersample: see vsd algos --details)")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  app.add_option("--max-depth", max_depth,
                 "bounces of mirror reflection and refraction, with shadows (ray tracing)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  app.add_option("--option", params,
                 "an algorithm's own option NAME=VALUE, repeatable (see vsd algos --details)");
  app.add_option("--allow-path", allow_paths,
                 "a folder the scene's files may refer into besides the scene's own, repeatable "
                 "(/ allows every path)");
}

glm::dvec3 parse_vec3(const std::string& flag, const std::string& text) {
  glm::dvec3 v;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int i = 0; i < 3; ++i) {
    while (p < end && *p == ' ') ++p;
    double x = 0;
    auto [next, ec] = std::from_chars(p, end, x);
    if (ec != std::errc() || !std::isfinite(x)) {
      throw Error(flag + ": expected three finite numbers X,Y,Z, got '" + text + "'");
    }
    v[i] = x;
    p = next;
    while (p < end && *p == ' ') ++p;
    if (i < 2) {
      if (p == end || *p != ',')
        throw Error(flag + ": expected three finite numbers X,Y,Z, got '" + text + "'");
      ++p;
    }
  }
  if (p != end) throw Error(flag + ": expected three finite numbers X,Y,Z, got '" + text + "'");
  return v;
}

namespace {

// Near and far that hug the scene's bounds as seen from this camera.
void fit_depth_range(const Bounds& b, Camera& c, bool keep_near, bool keep_far) {
  if (b.empty()) return;
  const glm::dvec3 fwd = camera_basis(c).forward;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 p(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y,
                       i & 4 ? b.max.z : b.min.z);
    const double d = glm::dot(p - c.eye, fwd);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double span = std::max(hi - lo, 1e-9);
  if (!keep_far) c.far = std::max(hi + 0.02 * span, 1e-6);
  if (!keep_near) c.near = std::max(lo - 0.02 * span, c.far * 1e-4);
}

}  // namespace

View ViewFlags::view(const Scene& scene) const {
  View v;
  v.width = width;
  v.height = height;
  if (width <= 0) throw Error("--width: must be > 0 (got " + std::to_string(width) + ")");
  if (height <= 0) throw Error("--height: must be > 0 (got " + std::to_string(height) + ")");
  const double aspect = double(width) / height;
  const Bounds bounds = scene.bounds();
  Camera& c = v.camera;
  c = scene.camera ? *scene.camera : frame_bounds(bounds, aspect);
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
  // Name the flag, not the camera field, where the user gave it.
  if (fovy && !(*fovy > 0 && *fovy < 180)) {
    throw Error("--fovy: must be in (0, 180) degrees (got " + std::to_string(*fovy) + ")");
  }
  if (ortho && !(*ortho > 0))
    throw Error("--ortho: must be > 0 (got " + std::to_string(*ortho) + ")");
  if (near && !(*near > 0)) throw Error("--near: must be > 0 (got " + std::to_string(*near) + ")");
  if ((near || far) && !(c.near < c.far)) {
    throw Error("--near/--far: near must be < far (got near " + std::to_string(c.near) + ", far " +
                std::to_string(c.far) + ")");
  }
  validate(v);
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
