// The z-buffer (depth buffer).
// This work is based on: E. Catmull, "A Subdivision Algorithm for Computer Display of Curved
// Surfaces", PhD thesis, University of Utah, 1974 (the depth buffer), with depth interpolated
// incrementally from the polygon's plane equation along and between scan lines as the lecture notes
// describe (z_{x+1} = z_x - A/C along a line; a constant step per line down the plane).
//
// Per frame: cull (core/backface), transform and clip in homogeneous space, set up fixed-point edge
// functions with the top-left rule (raster/triangle_setup), bin triangles into bands of scan lines
// and rasterise the bands in parallel, each in scene order, so the frame never depends on the
// thread count. The buffer stores window z in the chosen DepthFormat; after a band is done, each
// pixel's winning triangle gives the exact view-axis depth along the pixel-centre ray.
#include "algorithms/zbuffer/zbuffer.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <type_traits>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/backface.hpp"
#include "core/ray_generator.hpp"
#include "core/triangle_scene.hpp"
#include "explain/pictures.hpp"
#include "raster/binning.hpp"
#include "raster/depth_format.hpp"
#include "raster/scan.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

namespace {

constexpr int kBandHeight = 16;

struct Plane {
  glm::dvec3 n;
  double d;  // n . p = d on the plane
};

struct BandCounts {
  uint64_t tested = 0, written = 0;
};

class ZBuffer final : public Algorithm {
 public:
  ZBuffer() : Algorithm(zbuffer_info()) {}

 private:
  void build_scene(const Scene& scene) override {
    scene_ = triangulate(scene);
    faces_ = face_table(scene, scene_.flat);
    planes_.resize(scene_.triangles.size());
    for (size_t t = 0; t < planes_.size(); ++t) {
      const glm::uvec3& tri = scene_.triangles[t];
      const glm::dvec3 a(scene_.flat.positions[tri.x]), b(scene_.flat.positions[tri.y]),
          c(scene_.flat.positions[tri.z]);
      const glm::dvec3 n = glm::cross(b - a, c - a);
      planes_[t] = {n, glm::dot(n, a)};
    }
  }

  void render_frame(const View& view, const RenderOptions& options, Frame& frame) override {
    switch (options.depth_format) {
      case DepthFormat::kFloat32:
        return render_as<DepthFormat::kFloat32>(view, options, frame, zbuf32_);
      case DepthFormat::kUnorm24:
        return render_as<DepthFormat::kUnorm24>(view, options, frame, zbuf32u_);
      case DepthFormat::kUnorm16:
        return render_as<DepthFormat::kUnorm16>(view, options, frame, zbuf32u_);
      case DepthFormat::kReversedFloat32:
        return render_as<DepthFormat::kReversedFloat32>(view, options, frame, zbuf32_);
    }
    throw Error("zbuffer: unknown depth format");
  }

  // The buffers live across frames, so a sequence of frames allocates (and page-faults) nothing.
  // While a band is rasterised, frame.face holds the winning triangle's index; resolve() turns it
  // into the face id.
  template <DepthFormat F, class Stored>
  void render_as(const View& view, const RenderOptions& options, Frame& frame,
                 std::vector<Stored>& zbuf) {
    using Traits = DepthTraits<F>;
    const int w = view.width, h = view.height;
    const size_t pixels = size_t(w) * h;
    frame.reshape(w, h);
    zbuf.resize(pixels);
    tested_.resize(pixels);
    std::vector<uint32_t>& tested = tested_;
    int32_t* winner = frame.face.data();
    size_t culled = 0;
    const std::vector<uint8_t> drawn = cull_faces(faces_, view.camera, options.cull, culled);

    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
    BinnedTriangles& binned = binned_;
    std::vector<BandCounts> band_counts;
    arena.execute([&] {
      setup_and_bin(scene_, view, drawn, kBandHeight, binned);
      band_counts.resize(binned.bands);
      tbb::parallel_for(0, binned.bands, [&](int band) {
        const int y_begin = band * kBandHeight, y_end = std::min(h, y_begin + kBandHeight);
        const size_t p_begin = size_t(y_begin) * w, p_end = size_t(y_end) * w;
        std::fill(zbuf.begin() + p_begin, zbuf.begin() + p_end, Traits::kClear);
        std::fill(winner + p_begin, winner + p_end, -1);
        std::fill(tested.begin() + p_begin, tested.begin() + p_end, 0u);
        BandCounts& counts = band_counts[band];
        binned.for_each_in_band(band, [&](const RasterTriangle& t) {
          for_each_span(t, y_begin, y_end, [&](int y, int x0, int x1) {
            const size_t row = size_t(y) * w;
            Stored* depth = zbuf.data() + row;
            int32_t* win = winner + row;
            uint32_t* count = tested.data() + row;
            double z = t.z.at(x0, y);
            for (int x = x0; x <= x1; ++x, z += t.z.a) {
              const Stored v = Traits::encode(z);
              ++count[x];
              if (Traits::closer(v, depth[x])) {
                depth[x] = v;
                win[x] = int32_t(t.tri);
                ++counts.written;
              }
            }
            counts.tested += uint64_t(x1 - x0 + 1);
          });
        });
        resolve(view, frame, p_begin, p_end);
      });
    });

    uint64_t frags = 0, written = 0, covered = 0, max_count = 0;
    for (const BandCounts& c : band_counts) frags += c.tested, written += c.written;
    for (uint32_t c : tested) {
      covered += c > 0;
      max_count = std::max<uint64_t>(max_count, c);
    }
    Stats& s = frame.stats;
    s.set("triangles", double(scene_.triangles.size()));
    s.set("faces_degenerate", double(faces_.degenerate));
    s.set("faces_culled", double(culled));
    s.set("triangles_clipped", double(binned.counts.clipped));
    s.set("triangles_rejected", double(binned.counts.rejected));
    s.set("triangles_rasterized", double(binned.counts.rasterized));
    s.set("triangles_degenerate", double(binned.counts.degenerate));
    s.set("fragments_tested", double(frags));
    s.set("fragments_written", double(written));
    s.set("pixels_covered", double(covered));
    s.set("depth_complexity_mean", covered ? double(frags) / double(covered) : 0.0);
    s.set("depth_complexity_max", double(max_count));
    if (!options.explain_dir.empty())
      explain(options.explain_dir, view, F, zbuf, tested, uint32_t(max_count));
  }

  // Face ids and exact view-axis depth of the pixels [p_begin, p_end): depth is where the
  // pixel-centre ray (whose view-axis component is 1, so t is depth) meets the winning triangle's
  // plane, kept inside the triangle's own depth range (and the view volume's): a triangle seen
  // nearly edge-on covers a pixel centre only through snapping, and there the ray grazes its plane
  // and meets it anywhere.
  void resolve(const View& view, Frame& frame, size_t p_begin, size_t p_end) const {
    const int w = view.width;
    const RayGenerator rays(view);
    const glm::dvec3 eye = view.camera.eye, forward = camera_basis(view.camera).forward;
    for (size_t p = p_begin; p < p_end; ++p) {
      const int32_t t = frame.face[p];
      if (t < 0) {
        frame.depth[p] = std::numeric_limits<float>::infinity();
        continue;
      }
      frame.face[p] = scene_.tri_face[t];
      const PixelRay ray = rays.at(double(p % w) + 0.5, double(p / w) + 0.5);
      const Plane& pl = planes_[t];
      const double depth = (pl.d - glm::dot(pl.n, ray.origin)) / glm::dot(pl.n, ray.direction);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int k = 0; k < 3; ++k) {
        const double d =
            glm::dot(glm::dvec3(scene_.flat.positions[scene_.triangles[t][k]]) - eye, forward);
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      lo = std::max(lo, view.camera.near), hi = std::min(hi, view.camera.far);
      frame.depth[p] = float(std::clamp(std::isfinite(depth) ? depth : hi, lo, hi));
    }
  }

  template <class Stored>
  void explain(const std::string& dir, const View& view, DepthFormat format,
               const std::vector<Stored>& zbuf, const std::vector<uint32_t>& tested,
               uint32_t max_count) const {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error(dir + ": cannot create explain folder: " + ec.message());
    std::vector<double> stored(zbuf.size());
    for (size_t i = 0; i < zbuf.size(); ++i) {
      stored[i] = tested[i] ? double(zbuf[i]) : std::numeric_limits<double>::infinity();
    }
    const bool reversed = format == DepthFormat::kReversedFloat32;
    const char* value = reversed                          ? "1 - window z"
                        : format == DepthFormat::kUnorm24 ? "round(window z x 16777215)"
                        : format == DepthFormat::kUnorm16 ? "round(window z x 65535)"
                                                          : "window z";
    const Caption depth{
        "z-buffer: stored window z (" + std::string(depth_format_name(format)) + "), near = white",
        std::string("stored value: ") + value, "background: buffer still clear"};
    write_png(dir + "/depth_buffer.png", gray_picture(view.width, view.height, stored, depth,
                                                      {std::is_integral_v<Stored>, reversed}));
    write_png(dir + "/overdraw.png",
              heatmap_picture(view.width, view.height, tested, max_count,
                              {"z-buffer: fragments tested per pixel (depth complexity)",
                               "fragments tested per pixel", "0: no fragment (background)"}));
  }

  TriangleScene scene_;
  FaceTable faces_;
  std::vector<Plane> planes_;
  std::vector<float> zbuf32_;      // float32 and reversed-Z
  std::vector<uint32_t> zbuf32u_;  // 24- and 16-bit fixed point
  std::vector<uint32_t> tested_;   // fragments tested per pixel (depth complexity)
  BinnedTriangles binned_;
};

}  // namespace

const AlgorithmInfo& zbuffer_info() {
  static const AlgorithmInfo info = [] {
    AlgorithmInfo i{
        "zbuffer",
        "z-buffer: scan conversion with incremental depth, top-left fill rule (Catmull 1974)",
        {}};
    i.capabilities.depth_formats = {DepthFormat::kFloat32, DepthFormat::kUnorm24,
                                    DepthFormat::kUnorm16, DepthFormat::kReversedFloat32};
    return i;
  }();
  return info;
}

std::unique_ptr<Algorithm> make_zbuffer() { return std::make_unique<ZBuffer>(); }

}  // namespace vsd
