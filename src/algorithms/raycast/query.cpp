// vsd::SceneQuery (include/vsd/query.hpp): the ray caster's BVH and watertight test behind the
// public queries.
#include "vsd/query.hpp"

#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "algorithms/raycast/primary.hpp"

namespace vsd {

namespace {

using raycast::Cull;
using raycast::Hit;
using raycast::RayCounts;

// hit.t for "t <= tmax": the traversal keeps t < hit.t.
float upper(double tmax) {
  return std::nextafter(static_cast<float>(tmax), std::numeric_limits<float>::infinity());
}

raycast::Ray prepare(const Ray& ray) {
  return raycast::make_ray(glm::vec3(ray.origin), glm::vec3(ray.direction), 0.0f, Cull::kNone);
}

template <class F>
void parallel(size_t n, int threads, F&& body) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const auto& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) body(i);
    });
  });
}

}  // namespace

struct SceneQuery::Impl {
  raycast::RayScene scene;
  size_t faces = 0;

  RayHit describe(const Ray& ray, const Hit& h) const {
    const raycast::Prim& p = scene.prim(h.prim);
    RayHit r;
    r.face = scene.face_of(h);
    r.t = h.t;
    r.point = ray.origin + r.t * ray.direction;
    r.normal = scene.normal(h, r.point);
    if (p.shape == raycast::kTriangle) r.barycentric = {h.u, h.v};
    return r;
  }
};

SceneQuery::SceneQuery(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->scene.build(scene);
  impl_->faces = scene.face_count();
}

SceneQuery::~SceneQuery() = default;
SceneQuery::SceneQuery(SceneQuery&&) noexcept = default;
SceneQuery& SceneQuery::operator=(SceneQuery&&) noexcept = default;

RayHit SceneQuery::first_hit(const Ray& ray, double tmax) const {
  Hit h;
  h.t = upper(tmax);
  RayCounts counts;
  if (!impl_->scene.intersect<false>(prepare(ray), h, counts)) return {};
  return impl_->describe(ray, h);
}

bool SceneQuery::occluded(const Ray& ray, double tmax) const {
  Hit h;
  h.t = upper(tmax);
  RayCounts counts;
  return impl_->scene.intersect<true>(prepare(ray), h, counts);
}

bool SceneQuery::line_of_sight(const glm::dvec3& p, const glm::dvec3& q) const {
  constexpr double kEnds = 1e-4;
  raycast::Ray r =
      raycast::make_ray(glm::vec3(p), glm::vec3(q - p), static_cast<float>(kEnds), Cull::kNone);
  Hit h;
  h.t = static_cast<float>(1.0 - kEnds);
  RayCounts counts;
  return !impl_->scene.intersect<true>(r, h, counts);
}

std::vector<FaceCount> SceneQuery::visible_faces(const View& view, int threads) const {
  validate(view);
  std::vector<int32_t> seen(size_t(view.width) * view.height, -1);
  raycast::cast_primary(impl_->scene, view, Cull::kNone, threads,
                        [&](int, int x, int y, const Hit& h, const RayCounts&) {
                          if (h.prim != raycast::kTriangle) {
                            seen[size_t(y) * size_t(view.width) + size_t(x)] =
                                impl_->scene.face_of(h);
                          }
                        });
  std::vector<uint64_t> count(impl_->faces, 0);
  for (int32_t f : seen) {
    if (f >= 0) ++count[size_t(f)];
  }
  std::vector<FaceCount> out;
  for (size_t f = 0; f < count.size(); ++f) {
    if (count[f] > 0) out.push_back({int32_t(f), count[f]});
  }
  return out;
}

std::vector<RayHit> SceneQuery::first_hit(std::span<const Ray> rays, double tmax,
                                          int threads) const {
  std::vector<RayHit> out(rays.size());
  parallel(rays.size(), threads, [&](size_t i) { out[i] = first_hit(rays[i], tmax); });
  return out;
}

std::vector<uint8_t> SceneQuery::occluded(std::span<const Ray> rays, double tmax,
                                          int threads) const {
  std::vector<uint8_t> out(rays.size());
  parallel(rays.size(), threads, [&](size_t i) { out[i] = occluded(rays[i], tmax) ? 1 : 0; });
  return out;
}

}  // namespace vsd
