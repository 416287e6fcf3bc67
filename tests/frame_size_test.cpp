// vsd::check_frame_size: a frame the machine cannot hold, or past int32 pixel indices, is refused
// before anything is allocated, with what it would need; and the per-pixel estimates the
// algorithms declare are what they really allocate.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"
#include "vsd/shade.hpp"

namespace {

constexpr uint64_t kGiB = uint64_t{1} << 30;

std::string error_of(const std::string& algo, int w, int h, uint64_t available) {
  try {
    vsd::check_frame_size(vsd::algorithm_info(algo), w, h, available);
  } catch (const vsd::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FrameSize, RefusesWhatTheMemoryCannotHold) {
  EXPECT_EQ(error_of("zbuffer", 32768, 32768, 11 * kGiB + kGiB / 4),
            "32768×32768 needs 12.0 GiB with zbuffer (12 bytes per pixel); 11.2 GiB is available");
  EXPECT_EQ(error_of("raycast", 4096, 4096, 100 << 20),
            "4096×4096 needs 192.0 MiB with raycast (12 bytes per pixel); 100.0 MiB is available");
  EXPECT_EQ(error_of("zbuffer", 960, 720, 1 * kGiB), "(no error)");
}

TEST(FrameSize, RefusesMorePixelsThanInt32Indexes) {
  const uint64_t plenty = uint64_t{1} << 60;
  EXPECT_EQ(error_of("zbuffer", 46341, 46341, plenty),
            "46341×46341 is 2147488281 pixels; at most 2147483647, the most an int32 pixel index "
            "reaches");
  EXPECT_EQ(error_of("zbuffer", 2147483647, 1, plenty), "(no error)");
}

// Whatever this machine has, a million by a million is more; the render call refuses it too.
TEST(FrameSize, TheRenderCallRefusesBeforeAllocating) {
  const std::string e = error_of("zbuffer", 1000000, 1000000, vsd::available_memory());
  EXPECT_EQ(e.rfind("1000000×1000000 needs 10.9 TiB with zbuffer (12 bytes per pixel); ", 0), 0u)
      << e;
  EXPECT_GT(vsd::available_memory(), uint64_t{0});
  vsd::Scene scene;
  vsd::test::MeshBuilder b;
  b.face({b.vertex(1, 1), b.vertex(5, 1), b.vertex(1, 5)});
  vsd::test::add_mesh_object(scene, b.mesh);
  for (const vsd::AlgorithmInfo& info : vsd::algorithms()) {
    auto algo = vsd::make_algorithm(info.name);
    algo->build(scene);
    vsd::View v = vsd::test::pixel_view(1000000, 1000000);
    vsd::Frame frame;
    try {
      algo->render(v, vsd::RenderOptions{}, frame);
      ADD_FAILURE() << info.name << " rendered 10^12 pixels";
    } catch (const vsd::Error& err) {
      EXPECT_NE(std::string(err.what()).find("1000000×1000000 needs"), std::string::npos)
          << err.what();
    }
    EXPECT_TRUE(frame.face.empty());
  }
}

uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * uint64_t(sysconf(_SC_PAGESIZE));
}

// The estimate is honest: rendering and shading a frame grows the process by about that much.
TEST(FrameSize, EstimatesMatchWhatARenderAllocates) {
  // A fixed mmap threshold: glibc raises it when a large block is freed, and then one algorithm's
  // frame, freed, stays resident and is reused by the next, which seems to grow by nothing.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  vsd::Scene scene;
  vsd::test::MeshBuilder b;
  b.face({b.vertex(1, 1), b.vertex(500, 1), b.vertex(1, 500)});
  vsd::test::add_mesh_object(scene, b.mesh);
  for (const vsd::AlgorithmInfo& info : vsd::algorithms()) {
    SCOPED_TRACE(info.name);
    auto algo = vsd::make_algorithm(info.name);
    algo->build(scene);
    vsd::Frame warm = algo->render(vsd::test::pixel_view(64, 64), {});  // threads, first touches
    const int w = 2048, h = 2048;
    const vsd::View v = vsd::test::pixel_view(w, h);
    const uint64_t before = resident_bytes();
    vsd::Frame frame = algo->render(v, {});
    vsd::shade(frame, scene, v, vsd::ShadeMode::kLambert);
    const double grown = double(resident_bytes() - before) / (double(w) * h);
    // Under AddressSanitizer every 8 bytes the process touches map a byte of shadow memory.
#ifdef VSD_UNDER_ASAN
    constexpr double kShadow = 9.0 / 8.0;
#else
    constexpr double kShadow = 1.0;
#endif
    const double declared = double(info.capabilities.bytes_per_pixel) * kShadow;
    EXPECT_GT(grown, declared * 0.85) << grown << " bytes per pixel";
    EXPECT_LT(grown, declared * 1.15) << grown << " bytes per pixel";
  }
}

}  // namespace
