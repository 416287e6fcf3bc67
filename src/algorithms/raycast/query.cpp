// vsd::SceneQuery (include/vsd/query.hpp): the ray caster's BVH and watertight test behind the
// public queries.
#include "vsd/query.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "algorithms/raycast/primary.hpp"
#include "algorithms/raycast/query_rays.hpp"
#include "core/float_step.hpp"
#include "core/threads.hpp"
#include "vsd/error.hpp"

namespace vsd {

namespace {

using raycast::Cull;
using raycast::Hit;
using raycast::RayCounts;

using Prepared = raycast::QueryRay;

}  // namespace

namespace raycast {

QueryRay prepare_query(const vsd::Ray& r, const RaySpace& space) {
  const double near = r.tnear * space.scale, far = r.tmax * space.scale;
  float tnear = static_cast<float>(near);
  if (double(tnear) > near) tnear = next_down(tnear);
  float tmax = static_cast<float>(far);
  if (double(tmax) < far) tmax = next_up(tmax);
  QueryRay p{
      make_ray(glm::vec3(space.to_ray(r.origin)), glm::vec3(r.direction), tnear, Cull::kNone),
      next_up(tmax)};
  if (!(r.tnear <= r.tmax)) p.ray.valid = false;
  return p;
}

bool query_packet(const RayScene& scene, std::span<const vsd::Ray> rays, size_t first, size_t n,
                  Packet& packet) {
  // RayScene::coherent's test, ray by ray, so that an incoherent run stops early.
  const glm::dvec3 d0 = glm::normalize(rays[first].direction);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  packet.size = int(n);
  for (size_t i = 0; i < n; ++i) {
    const vsd::Ray& r = rays[first + i];
    const QueryRay p = prepare_query(r, scene.space());
    // Packets need tnear >= 0 (their slab test does not widen a negative far distance).
    if (!p.ray.valid || !(p.ray.tnear >= 0) ||
        !(glm::dot(glm::normalize(r.direction), d0) >= RayScene::kCoherentCos)) {
      return false;
    }
    lo = glm::min(lo, glm::dvec3(p.ray.org)), hi = glm::max(hi, glm::dvec3(p.ray.org));
    packet.ray[i] = p.ray;
    packet.hit[i] = Hit{};
    packet.hit[i].t = p.tmax;
    packet.counts[i] = RayCounts{};
  }
  return glm::length(hi - lo) <= scene.coherent_spread();
}

namespace {

// The Morton code's bits, shared by the coordinates that vary; a 5-bit direction class above them.
constexpr int kMortonBits = 27;
// The spread of unit-direction components that RayScene::kCoherentCos allows: about
// sqrt(2 (1 - cos)).
const double kDirectionSpread = std::sqrt(2 * (1 - RayScene::kCoherentCos));

// Sorts (key << 32 | position) by key, stably (least significant digit first, 11 bits a pass).
void radix_sort_by_key(std::vector<uint64_t>& v) {
  std::vector<uint64_t> tmp(v.size());
  for (int shift = 32; shift < 64; shift += 11) {
    std::vector<uint32_t> count(2049, 0);
    for (uint64_t x : v) ++count[((x >> shift) & 2047) + 1];
    for (size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
    for (uint64_t x : v) tmp[count[(x >> shift) & 2047]++] = x;
    v.swap(tmp);
  }
}

// A ray's six sort coordinates: its origin and its unit direction, 0 where not finite.
void sort_coords(const vsd::Ray& r, float (&c)[6]) {
  const glm::vec3 o(r.origin), d(r.direction);
  const glm::vec3 u = d / std::sqrt(glm::dot(d, d));
  for (int k = 0; k < 3; ++k) c[k] = o[k], c[3 + k] = u[k];
  for (float& x : c) x = std::isfinite(x) ? x : 0.0f;
}

}  // namespace

std::vector<uint32_t> stream_order(const RayScene& scene, std::span<const vsd::Ray> rays,
                                   std::span<const uint32_t> which) {
  const size_t n = which.size();
  // The coordinates' ranges, from up to 4096 rays spread over the batch (a ray outside them is
  // quantised to their edge).
  float lo[6], hi[6];
  std::fill(lo, lo + 6, std::numeric_limits<float>::infinity());
  std::fill(hi, hi + 6, -std::numeric_limits<float>::infinity());
  const size_t stride = std::max<size_t>(1, n / 4096);
  for (size_t i = 0; i < n; i += stride) {
    float c[6];
    sort_coords(rays[which[i]], c);
    for (int k = 0; k < 6; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
  }
  // How many places a coherent run could be in, were the rays spread evenly over their ranges:
  // with fewer than kPacket rays to each, sorted neighbours would not go together either.
  const double origin_spread = scene.coherent_spread() / scene.space().scale;  // in the world
  double cells = 1;
  for (int k = 0; k < 6; ++k) {
    cells *= std::max(1.0, double(hi[k] - lo[k]) / (k < 3 ? origin_spread : kDirectionSpread));
  }
  if (!(double(n) >= double(kPacket) * cells)) return {};

  int varying[6], m = 0;
  for (int k = 0; k < 6; ++k) {
    if (hi[k] > lo[k]) varying[m++] = k;
  }
  const int bits = m > 0 ? kMortonBits / m : 0;
  float scale[6];
  for (int k = 0; k < 6; ++k) scale[k] = hi[k] > lo[k] ? float(1 << bits) / (hi[k] - lo[k]) : 0;
  const uint32_t top = (1u << bits) - 1;
  // A byte's bits spread m apart, for the interleaving (bits <= 13 when m >= 2).
  uint32_t spread[256] = {};
  for (uint32_t v = 0; v < 256; ++v) {
    for (int b = 0; b < 8 && b * m < 32; ++b) spread[v] |= ((v >> b) & 1u) << (b * m);
  }
  std::vector<uint64_t> keyed(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const auto& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      float c[6];
      sort_coords(rays[which[i]], c);
      // The class: the dominant axis of the direction and its signs.
      int axis = 0;
      for (int k = 1; k < 3; ++k) axis = std::abs(c[3 + k]) > std::abs(c[3 + axis]) ? k : axis;
      const uint32_t cls = uint32_t(axis * 8 + (c[3] < 0) + 2 * (c[4] < 0) + 4 * (c[5] < 0));
      uint32_t morton = 0;
      for (int j = 0; j < m; ++j) {
        const int k = varying[j];
        const uint32_t q = std::min(uint32_t(std::max((c[k] - lo[k]) * scale[k], 0.0f)), top);
        morton |= m == 1 ? q : (spread[q & 255] | spread[q >> 8] << (8 * m)) << (m - 1 - j);
      }
      keyed[i] = uint64_t(cls << kMortonBits | morton) << 32 | i;
    }
  });
  radix_sort_by_key(keyed);
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = which[uint32_t(keyed[i])];
  return order;
}

}  // namespace raycast

struct SceneQuery::Impl {
  raycast::RayScene scene;
  size_t faces = 0;
  // The arenas of the batches' worker counts, kept from batch to batch.
  mutable ArenaCache arenas;

  // A query ray prepared for the ray caster's space (RayScene::space), and its nearest (kAnyHit:
  // any) hit within its bounds.
  Prepared prepared(const Ray& ray) const { return raycast::prepare_query(ray, scene.space()); }
  // A hit's t along the caller's ray.
  double world_t(const Hit& h) const { return double(h.t) / scene.space().scale; }
  template <bool kAnyHit>
  bool intersect(const Prepared& p, Hit& h) const {
    h = Hit{};
    h.t = p.tmax;
    RayCounts counts;
    return scene.intersect<kAnyHit>(p.ray, h, counts);
  }

  glm::dvec2 barycentric(const Hit& h) const {
    return scene.prim(h.prim).shape == raycast::kTriangle ? glm::dvec2(h.u, h.v) : glm::dvec2(0.0);
  }
  // The hit `h` that the float ray `ray` found.
  RayHit describe(const raycast::Ray& ray, const Hit& h) const {
    RayHit r;
    r.face = scene.face_of(h);
    r.object = scene.object_of(r.face);
    r.t = world_t(h);
    const raycast::SurfacePoint s = scene.surface_point(ray, h);
    r.point = scene.space().to_world(s.point);
    r.normal = s.normal;
    r.barycentric = barycentric(h);
    return r;
  }

  // Runs f in the caller's arena (threads = 0) or in the kept arena of `threads` workers.
  template <class F>
  void run(int threads, F&& f) const {
    if (threads < 0)
      throw Error("SceneQuery: threads must be >= 0, not " + std::to_string(threads));
    if (threads == 0) return f();
    arenas(threads).execute(f);
  }

  // Answers a batch. A run of kPacket rays (by index) goes down the tree as one packet where
  // answer_packet(run, packet) can take it (query_packet's coherence, then the traversal: true
  // when every lane is answered; lane(i, packet, k) then writes ray i's answer from lane k). The
  // rays of the other runs go again in stream_order, in runs that go as packets where they can;
  // the rest (all of them where stream_order does not sort) go to alone(indices), which answers
  // them without packets. The runs are fixed by the rays alone, so nothing depends on the threads.
  template <class AnswerPacket, class Lane, class Alone>
  void batch(std::span<const Ray> rays, int threads, AnswerPacket&& answer_packet, Lane&& lane,
             Alone&& alone) const {
    constexpr size_t kRun = raycast::kPacket;
    // A run of rays as a packet, if it can go as one.
    const auto packed = [&](std::span<const Ray> run, auto&& index) {
      raycast::Packet packet;
      if (!answer_packet(run, packet)) return false;
      for (size_t k = 0; k < run.size(); ++k) lane(index(k), packet, k);
      return true;
    };
    const size_t runs = (rays.size() + kRun - 1) / kRun;
    std::vector<uint8_t> failed(runs, 0);
    run(threads, [&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, runs, 16), [&](const auto& r) {
        for (size_t c = r.begin(); c != r.end(); ++c) {
          const size_t first = c * kRun;
          const auto index = [&](size_t k) { return first + k; };
          failed[c] = !packed(rays.subspan(first, std::min(kRun, rays.size() - first)), index);
        }
      });
    });
    std::vector<uint32_t> rest;
    for (size_t c = 0; c < runs; ++c) {
      for (size_t i = c * kRun; failed[c] && i < std::min(rays.size(), (c + 1) * kRun); ++i)
        rest.push_back(uint32_t(i));
    }
    if (rest.empty()) return;
    run(threads, [&] {
      const std::vector<uint32_t> order = raycast::stream_order(scene, rays, rest);
      if (order.empty()) {  // too spread out to sort into packets
        tbb::parallel_for(tbb::blocked_range<size_t>(0, rest.size(), 256), [&](const auto& r) {
          alone(std::span<const uint32_t>(rest).subspan(r.begin(), r.size()));
        });
        return;
      }
      const size_t n = order.size();
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, (n + kRun - 1) / kRun, 16), [&](const auto& r) {
            std::vector<uint32_t> left;  // of the runs that do not go as packets
            for (size_t c = r.begin(); c != r.end(); ++c) {
              const size_t first = c * kRun, m = std::min(kRun, n - first);
              // The rays two runs ahead, from all over the batch: each is a miss.
              for (size_t k = first + 2 * kRun; k < std::min(n, first + 3 * kRun); ++k) {
                __builtin_prefetch(&rays[order[k]]);
                __builtin_prefetch(reinterpret_cast<const char*>(&rays[order[k]]) + sizeof(Ray) -
                                   1);
              }
              Ray run[kRun];
              for (size_t k = 0; k < m; ++k) run[k] = rays[order[first + k]];
              const auto index = [&](size_t k) { return order[first + k]; };
              if (!packed(std::span<const Ray>(run, m), index))
                left.insert(left.end(), order.begin() + first, order.begin() + first + m);
            }
            alone(left);
          });
    });
  }

  // Rays [which] without packets, as the single queries answer them: prepared, then cast together
  // by RayScene::intersect_many (any_hit: any hit); answer(i, ray, hit, found) for each.
  template <class Answer>
  void many(std::span<const Ray> rays, std::span<const uint32_t> which, bool any_hit,
            Answer&& answer) const {
    constexpr size_t kMany = 256;
    raycast::Ray r[kMany];
    Hit h[kMany];
    for (size_t first = 0; first < which.size(); first += kMany) {
      const size_t m = std::min(kMany, which.size() - first);
      for (size_t k = 0; k < m; ++k) {
        const Prepared p = prepared(rays[which[first + k]]);
        r[k] = p.ray;
        h[k] = Hit{};
        h[k].t = p.tmax;
      }
      scene.intersect_many(std::span(r, m), std::span(h, m), any_hit);
      for (size_t k = 0; k < m; ++k)
        answer(which[first + k], r[k], h[k], h[k].prim != raycast::kTriangle);
    }
  }
};

SceneQuery::SceneQuery(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->scene.build(scene);
  impl_->faces = scene.face_count();
}

SceneQuery::~SceneQuery() = default;
SceneQuery::SceneQuery(SceneQuery&&) noexcept = default;
SceneQuery& SceneQuery::operator=(SceneQuery&&) noexcept = default;

RayHit SceneQuery::first_hit(const Ray& ray) const {
  const Prepared p = impl_->prepared(ray);
  Hit h;
  if (!impl_->intersect<false>(p, h)) return {};
  return impl_->describe(p.ray, h);
}

bool SceneQuery::occluded(const Ray& ray) const {
  Hit h;
  return impl_->intersect<true>(impl_->prepared(ray), h);
}

void SceneQuery::all_hits(const Ray& ray, std::vector<RayHit>& out) const {
  out.clear();
  const Prepared p = impl_->prepared(ray);
  thread_local std::vector<Hit> hits;
  hits.clear();
  RayCounts counts;
  impl_->scene.intersect_all(p.ray, p.tmax, hits, counts);
  for (const Hit& h : hits) out.push_back(impl_->describe(p.ray, h));
  std::sort(out.begin(), out.end(), [](const RayHit& a, const RayHit& b) {
    return a.t < b.t || (a.t == b.t && a.face < b.face);
  });
}

bool SceneQuery::line_of_sight(const glm::dvec3& p, const glm::dvec3& q) const {
  // What the float rounding of an end cannot tell apart from it: 4 ulps of its largest
  // coordinate, or of the segment's (the direction is rounded too), as a fraction of the length.
  const glm::dvec3 d = q - p;
  const double length = glm::length(d);
  const auto rounding = [&](const glm::dvec3& end) {
    const glm::dvec3 a = glm::abs(end - impl_->scene.space().shift), e = glm::abs(d);
    return 0x1p-21 * (std::max({a.x, a.y, a.z}) + std::max({e.x, e.y, e.z})) / length;
  };
  const double tnear = rounding(p), tmax = 1 - rounding(q);
  if (!(tnear < tmax)) return true;  // shorter than its ends' rounding, or not finite
  return !occluded({p, d, tnear, tmax});
}

std::vector<FaceCount> SceneQuery::visible_faces(const View& view, int threads) const {
  validate(view);
  std::vector<int32_t> seen(size_t(view.width) * view.height, -1);
  impl_->run(threads, [&] {
    raycast::cast_primary(
        impl_->scene, view, Cull::kNone, [&](int, int x, int y, const Hit& h, const RayCounts&) {
          if (h.prim != raycast::kTriangle) {
            seen[size_t(y) * size_t(view.width) + size_t(x)] = impl_->scene.face_of(h);
          }
        });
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

namespace {

template <class T>
void check_size(std::span<T> out, size_t rays, const char* name) {
  if (!out.empty() && out.size() != rays) {
    throw Error(std::string("SceneQuery: output span ") + name + " has " +
                std::to_string(out.size()) + " elements for " + std::to_string(rays) + " rays");
  }
}

}  // namespace

void SceneQuery::first_hit(std::span<const Ray> rays, const RayHitSpans& out, int threads) const {
  check_size(out.face, rays.size(), "face");
  check_size(out.object, rays.size(), "object");
  check_size(out.t, rays.size(), "t");
  check_size(out.point, rays.size(), "point");
  check_size(out.normal, rays.size(), "normal");
  check_size(out.barycentric, rays.size(), "barycentric");
  const raycast::RayScene& scene = impl_->scene;
  // Ray i's answer: found is whether hit h (by the prepared ray) is one.
  const auto write = [&](size_t i, const raycast::Ray& ray, const Hit& h, bool found) {
    if (!found) {
      if (!out.face.empty()) out.face[i] = -1;
      if (!out.object.empty()) out.object[i] = -1;
      if (!out.t.empty()) out.t[i] = std::numeric_limits<double>::infinity();
      if (!out.point.empty()) out.point[i] = glm::dvec3(0.0);
      if (!out.normal.empty()) out.normal[i] = glm::dvec3(0.0);
      if (!out.barycentric.empty()) out.barycentric[i] = glm::dvec2(0.0);
      return;
    }
    // Only what is asked for: the normal and the object take a look-up each.
    const int32_t face = scene.face_of(h);
    if (!out.face.empty()) out.face[i] = face;
    if (!out.object.empty()) out.object[i] = scene.object_of(face);
    if (!out.t.empty()) out.t[i] = impl_->world_t(h);
    if (!out.point.empty() || !out.normal.empty()) {
      const raycast::SurfacePoint s = scene.surface_point(ray, h);
      if (!out.point.empty()) out.point[i] = scene.space().to_world(s.point);
      if (!out.normal.empty()) out.normal[i] = s.normal;
    }
    if (!out.barycentric.empty()) out.barycentric[i] = impl_->barycentric(h);
  };
  // A packet lane finds what its ray finds alone.
  impl_->batch(
      rays, threads,
      [&](std::span<const Ray> run, raycast::Packet& packet) {
        if (!raycast::query_packet(scene, run, 0, run.size(), packet)) return false;
        scene.intersect(packet, bvh::Entry{});
        return true;
      },
      [&](size_t i, const raycast::Packet& packet, size_t k) {
        write(i, packet.ray[k], packet.hit[k], packet.hit[k].prim != raycast::kTriangle);
      },
      [&](std::span<const uint32_t> which) { impl_->many(rays, which, false, write); });
}

void SceneQuery::occluded(std::span<const Ray> rays, std::span<uint8_t> out, int threads) const {
  if (out.size() != rays.size()) {
    throw Error("SceneQuery: output span has " + std::to_string(out.size()) + " elements for " +
                std::to_string(rays.size()) + " rays");
  }
  impl_->batch(
      rays, threads,
      [&](std::span<const Ray> run, raycast::Packet& packet) {
        return raycast::query_packet(impl_->scene, run, 0, run.size(), packet) &&
               impl_->scene.occluded(packet);
      },
      [&](size_t i, const raycast::Packet& packet, size_t k) {
        out[i] = packet.hit[k].prim != raycast::kTriangle;
      },
      [&](std::span<const uint32_t> which) {
        impl_->many(rays, which, true, [&](size_t i, const raycast::Ray&, const Hit&, bool found) {
          out[i] = found ? 1 : 0;
        });
      });
}

}  // namespace vsd
