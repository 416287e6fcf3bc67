#include "embree_reference.hpp"

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "vsd/error.hpp"

namespace vsd {

struct EmbreeRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int32_t> tri_face;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
  void check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE) {
      throw Error(std::string("embree: ") + what + " failed (error " + std::to_string(err) + ")");
    }
  }
};

EmbreeRenderer::EmbreeRenderer(const TriangleScene& ts) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (m.device == nullptr) throw Error("embree: cannot create a device");
  m.tri_face.assign(ts.tri_face.begin(), ts.tri_face.end());
  m.scene = rtcNewScene(m.device);
  // Robust traversal: no ray slips through a shared edge, which a reference must not allow.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  if (!ts.triangles.empty()) {
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    // New (Embree-owned) buffers get the tail padding Embree's SIMD loads need.
    void* vertices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                             sizeof(glm::vec3), ts.flat.positions.size());
    void* indices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                            sizeof(glm::uvec3), ts.triangles.size());
    m.check("allocating buffers");
    std::memcpy(vertices, ts.flat.positions.data(), ts.flat.positions.size() * sizeof(glm::vec3));
    std::memcpy(indices, ts.triangles.data(), ts.triangles.size() * sizeof(glm::uvec3));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(m.scene);
  m.check("building the BVH");
}

EmbreeRenderer::~EmbreeRenderer() = default;

Frame EmbreeRenderer::render(const View& view) const {
  validate(view);
  Frame frame(view.width, view.height);
  const float tnear = static_cast<float>(view.camera.near);
  const float tfar = static_cast<float>(view.camera.far);
  tbb::parallel_for(tbb::blocked_range<int>(0, view.height),
                    [&](const tbb::blocked_range<int>& rows) {
                      RTCIntersectContext context;
                      rtcInitIntersectContext(&context);
                      for (int y = rows.begin(); y != rows.end(); ++y) {
                        for (int x = 0; x < view.width; ++x) {
                          // The direction's view-axis component is 1, so ray t is view-axis depth
                          // and the near/far planes are exactly tnear/tfar.
                          const PixelRay pr = pixel_ray(view, x + 0.5, y + 0.5);
                          RTCRayHit rh{};
                          rh.ray.org_x = static_cast<float>(pr.origin.x);
                          rh.ray.org_y = static_cast<float>(pr.origin.y);
                          rh.ray.org_z = static_cast<float>(pr.origin.z);
                          rh.ray.dir_x = static_cast<float>(pr.direction.x);
                          rh.ray.dir_y = static_cast<float>(pr.direction.y);
                          rh.ray.dir_z = static_cast<float>(pr.direction.z);
                          rh.ray.tnear = tnear;
                          rh.ray.tfar = tfar;
                          rh.ray.mask = 0xffffffffu;
                          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                          rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
                          rtcIntersect1(impl_->scene, &context, &rh);
                          if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                          const size_t i = frame.pixel(x, y);
                          frame.face[i] = impl_->tri_face[rh.hit.primID];
                          frame.depth[i] = rh.ray.tfar;
                        }
                      }
                    });
  return frame;
}

Frame embree_render(const TriangleScene& scene, const View& view) {
  return EmbreeRenderer(scene).render(view);
}

}  // namespace vsd
