// The command line: the contract of DESIGN.md §3, and a one-line error with a non-zero exit (never
// a crash) for every kind of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "png_util.hpp"
#include "test_util.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/error.hpp"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code;
  bool signalled;
  std::string out, err;
};

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("vsd_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `vsd ARGS` in the scratch folder, after the shell commands `prefix` (e.g. a ulimit).
CliRun vsd_in_shell(const std::string& prefix, const std::string& args) {
  const fs::path out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  const std::string cmd = "cd '" + scratch().string() + "' && " + prefix + "'" VSD_CLI "' " + args +
                          " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, WIFSIGNALED(status) != 0, slurp(out),
          slurp(err)};
}

CliRun vsd(const std::string& args) { return vsd_in_shell("", args); }

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

// A failing run: non-zero exit, no signal, and exactly one line on stderr containing every
// `needle`.
void expect_error(const std::string& args, std::initializer_list<std::string> needles) {
  SCOPED_TRACE("vsd " + args);
  const CliRun r = vsd(args);
  EXPECT_FALSE(r.signalled);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.exit_code, -1);
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << r.err;
}

const std::string kCube =
    "OFF\n8 6 0\n-1 -1 -1\n-1 -1 1\n-1 1 -1\n-1 1 1\n1 -1 -1\n1 -1 1\n1 1 -1\n1 1 1\n"
    "4 0 1 3 2\n4 4 6 7 5\n4 0 4 5 1\n4 2 3 7 6\n4 0 2 6 4\n4 1 5 7 3\n";

TEST(Cli, AlgosListsTheZBuffer) {
  const CliRun r = vsd("algos");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("zbuffer", 0), 0u) << r.out;
}

TEST(Cli, RenderWithoutArgumentsWritesVsdPng) {
  fs::remove(scratch() / "vsd.png");
  const CliRun r = vsd("render --width 160 --height 120");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "quiet when not on a terminal: " << r.err;
  ASSERT_TRUE(fs::exists(scratch() / "vsd.png"));
  EXPECT_EQ(slurp(scratch() / "vsd.png").substr(1, 3), "PNG");
}

TEST(Cli, RenderWritesIdsDepthStatsAndExplain) {
  const fs::path cube = write("cube.off", kCube);
  const CliRun r = vsd("render " + cube.string() +
                       " --width 64 --height 48 --out c.png --ids c_ids.npy --depth c_depth.npy"
                       " --stats c.json --explain c_explain --cull back --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string ids = slurp(scratch() / "c_ids.npy"), depth = slurp(scratch() / "c_depth.npy");
  EXPECT_EQ(ids.substr(1, 5), "NUMPY");
  EXPECT_NE(ids.find("'descr': '<i4'"), std::string::npos);
  EXPECT_NE(ids.find("(48, 64)"), std::string::npos);
  EXPECT_NE(depth.find("'descr': '<f4'"), std::string::npos);
  EXPECT_EQ((ids.size() - 64 * 48 * 4) % 64, 0u);  // header padded to 64 bytes
  const std::string stats = slurp(scratch() / "c.json");
  EXPECT_NE(stats.find("\"fragments_tested\""), std::string::npos);
  EXPECT_NE(stats.find("\"faces_culled\": 3"), std::string::npos)
      << stats;  // a cube shows three faces
  EXPECT_TRUE(fs::exists(scratch() / "c_explain" / "overdraw.png"));
  EXPECT_TRUE(fs::exists(scratch() / "c_explain" / "depth_buffer.png"));
}

TEST(Cli, DegenerateFacesAreKeptAndReported) {
  const fs::path p =
      write("degenerate.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 0\n3 0 1 2\n3 0 1 3\n");
  const CliRun r = vsd("render " + p.string() + " --width 32 --height 32 --stats d.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 degenerate face"), std::string::npos) << r.err;
  EXPECT_NE(slurp(scratch() / "d.json").find("\"faces_degenerate\": 1"), std::string::npos);
}

// `vsd occlusion`: a wall hides the cube behind it, not the one beside it; each object's answer
// in the table and the JSON, both modes, and its buffer as a picture.
TEST(Cli, OcclusionNamesTheHiddenObjects) {
  const fs::path scene = write("occlusion.json", R"({
    "meshes": {
      "box": {"positions": [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                            [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
              "faces": [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [3, 7, 6, 2], [0, 4, 7, 3],
                        [1, 2, 6, 5]]},
      "wall": {"positions": [[-3, -3, 0], [3, -3, 0], [3, 3, 0], [-3, 3, 0]],
               "faces": [[0, 1, 2, 3]]}
    },
    "objects": [
      {"mesh": "wall"},
      {"mesh": "box", "transform": {"translate": [0, 0, -4]}},
      {"mesh": "box", "transform": {"translate": [9, 0, -4]}},
      {"mesh": "box", "transform": {"translate": [0, 0, -90]}}
    ],
    "camera": {"eye": [0, 0, 10], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 60,
               "near": 0.5, "far": 50}
  })");
  for (const std::string mode : {"exact", "fast"}) {
    SCOPED_TRACE(mode);
    const CliRun r = vsd("occlusion '" + scene.string() + "' --mode " + mode +
                         " --width 200 --height 150 --json occ.json --depth-png occ.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(scratch() / "occ.json"));
    ASSERT_EQ(j["objects"].size(), 4u);
    EXPECT_EQ(j["objects"][0]["box"], "visible");      // the wall
    EXPECT_EQ(j["objects"][1]["box"], "occluded");     // behind it
    EXPECT_EQ(j["objects"][2]["box"], "visible");      // beside it
    EXPECT_EQ(j["objects"][3]["box"], "view-culled");  // beyond the far plane
    if (mode == "exact") {
      EXPECT_EQ(j["objects"][0]["faces_answer"], "visible");
      EXPECT_EQ(j["objects"][1]["faces_answer"], "occluded");
    }
    EXPECT_EQ(j["stats"]["occluder_triangles"], 2 + 3 * 12);
    EXPECT_NE(r.out.find("occluded"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(scratch() / "occ.png"));
  }
  expect_error("occlusion --mode quick", {"--mode", "exact or fast", "quick"});
  expect_error("occlusion --depth-png x.jpg", {"--depth-png", "x.jpg"});
}

TEST(Cli, BenchWritesTheContractJson) {
  const fs::path cube = write("bench_cube.off", kCube);
  const CliRun r = vsd("bench " + cube.string() +
                       " --algo zbuffer --frames 3 --width 64 --height 48 --json b.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string j = slurp(scratch() / "b.json");
  for (const char* key :
       {"\"results\"", "\"algo\": \"zbuffer\"", "\"frame_ms_median\"", "\"frame_ms_min\"",
        "\"frames\": 3", "\"faces\": 6", "\"width\": 64", "\"height\": 48"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
}

// --move-dynamic turns the dynamic objects between frames and times the updates: the BSP keeps
// its one tree; a scene without dynamic objects is refused.
TEST(Cli, BenchMovesDynamicObjects) {
  write("moving_cube.off", kCube);
  const fs::path scene = write("moving.json", R"({"meshes": {"cube": "moving_cube.off"},
      "objects": [{"mesh": "cube"},
                  {"mesh": "cube", "dynamic": true, "transform": {"translate": [3, 0, 0]}}]})");
  const CliRun r = vsd("bench " + scene.string() +
                       " --algo zbuffer,bsp --move-dynamic --frames 4 --width 64 --height 48 "
                       "--json m.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("update "), std::string::npos) << r.out;
  const std::string j = slurp(scratch() / "m.json");
  EXPECT_NE(j.find("\"update_ms_median\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"tree_builds\": 1"), std::string::npos) << j;
  expect_error("bench " + write("still.off", kCube).string() + " --move-dynamic --frames 1",
               {"--move-dynamic", "still.off", "no dynamic objects"});
}

TEST(Cli, BadInputGivesOneClearLine) {
  const fs::path cube = write("ok.off", kCube);
  const std::string c = cube.string();
  expect_error("render /nonexistent/x.off", {"/nonexistent/x.off"});
  expect_error("render " + write("x.xyz", "hello").string(), {"x.xyz", "format"});
  expect_error("render " + write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n").string(),
               {"bad.off"});
  expect_error(
      "render " + write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").string(),
      {"range.off", "7"});
  expect_error(
      "render " + write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n").string(),
      {"nan.off"});
  expect_error("render " + write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").string(),
               {"bad.obj", "9"});
  expect_error("render " + write("junk.obj", "v 0 0 zero\n").string(), {"junk.obj"});
  expect_error(
      "render " +
          write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n").string(),
      {"bad.ply"});
  expect_error("render " + write("bad.json", "{\"objects\": [ }").string(), {"bad.json"});
  expect_error("render " + c + " --width 0", {"width"});
  expect_error("render " + c + " --height -3", {"height"});
  expect_error("render " + c + " --near 0", {"near"});
  expect_error("render " + c + " --near -1", {"near"});
  expect_error("render " + c + " --near 5 --far 2", {"near", "far"});
  expect_error("render " + c + " --near 2 --far 2", {"near", "far"});
  expect_error("render " + c + " --fovy 0", {"fovy"});
  expect_error("render " + c + " --fovy 180", {"fovy"});
  expect_error("render " + c + " --fovy 200", {"fovy"});
  expect_error("render " + c + " --algo nope", {"nope", "zbuffer"});
  expect_error("render " + c + " --eye 1,2", {"--eye"});
  expect_error("render " + c + " --eye a,b,c", {"--eye"});
  expect_error("render " + c + " --target 1,2,3,4", {"--target"});
  expect_error("render " + c + " --up 0,0,0", {"up"});
  expect_error("render " + c + " --eye nan,0,0", {"--eye"});
  expect_error("render " + c + " --width abc", {"width"});
  expect_error("bench " + c + " --algo zbuffer,nope --frames 1", {"nope"});
  expect_error("render " + c + " --samples 2",
               {"--samples: zbuffer does not supersample (algorithms that do: raycast, warnock)"});
  expect_error("render " + c + " --max-depth 3", {"--max-depth", "zbuffer", "raycast"});
  expect_error("render " + c + " --svg x.svg", {"--svg", "zbuffer makes no vector output"});
  expect_error("render " + c + " --visible-polygons v.json", {"--visible-polygons", "zbuffer"});
  expect_error("render " + c + " --algo raycast --depth-format unorm16",
               {"--depth-format unorm16: raycast keeps no depth buffer", "zbuffer"});
  expect_error("render " + c + " --option nope=1", {"--option nope", "zbuffer", "bins"});
  expect_error("render " + c + " --option bins=diagonal", {"--option bins=diagonal", "bands"});
  expect_error("render " + c + " --option nonsense", {"--option", "NAME=VALUE"});
  expect_error("render " + c + " --algo raycast --samples 0", {"--samples"});
  expect_error("render " + c + " --algo raycast --samples 17", {"--samples"});
  expect_error("render " + c + " --algo raycast --max-depth 17", {"--max-depth"});
  expect_error("bench " + c + " --algo raycast,zbuffer --samples 2 --frames 1", {"--samples"});
}

TEST(Cli, RayTracedRenderWritesItsOwnColour) {
  const std::string scene = VSD_SOURCE_DIR "/scenes/mirror_and_glass.json";
  const CliRun flat =
      vsd("render " + scene + " --algo raycast --width 64 --height 48 --out flat.png");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const CliRun traced = vsd("render " + scene +
                            " --algo raycast --width 64 --height 48 --samples 2 --max-depth 4 "
                            "--out traced.png --stats traced.json");
  ASSERT_EQ(traced.exit_code, 0) << traced.err;
  EXPECT_NE(slurp(scratch() / "flat.png"), slurp(scratch() / "traced.png"));
  EXPECT_NE(slurp(scratch() / "traced.json").find("trace_rays"), std::string::npos);
}

// The A-buffer composites the glass panes the z-buffer draws opaque (and the CLI says so only
// for the z-buffer); its filters are options; its ids are the z-buffer's.
TEST(Cli, ABufferCompositesTransparencyWithItsFilters) {
  const std::string scene = VSD_SOURCE_DIR "/scenes/glass_panes.json";
  const std::string view = " --width 64 --height 48";
  const CliRun z = vsd("render " + scene + view + " --out z.png --ids z.npy");
  ASSERT_EQ(z.exit_code, 0) << z.err;
  EXPECT_NE(z.err.find("3 materials with opacity < 1; zbuffer draws every face opaque"),
            std::string::npos)
      << z.err;
  const CliRun box = vsd("render " + scene + view + " --algo abuffer --out box.png --ids a.npy");
  ASSERT_EQ(box.exit_code, 0) << box.err;
  EXPECT_EQ(box.err.find("opacity"), std::string::npos) << box.err;
  const CliRun tent = vsd("render " + scene + view + " --algo abuffer --option filter=tent " +
                          "--out tent.png --stats tent.json");
  ASSERT_EQ(tent.exit_code, 0) << tent.err;
  EXPECT_NE(slurp(scratch() / "z.png"), slurp(scratch() / "box.png"));
  EXPECT_NE(slurp(scratch() / "box.png"), slurp(scratch() / "tent.png"));
  EXPECT_EQ(slurp(scratch() / "z.npy"), slurp(scratch() / "a.npy"));
  EXPECT_NE(slurp(scratch() / "tent.json").find("\"filter_radius_pixels\": 1"), std::string::npos);
  expect_error("render " + scene + view + " --algo abuffer --option filter=lanczos",
               {"--option filter=lanczos", "box, tent, gaussian"});
}

// The values of a .npy (<i4 or <f4) after its header, row-major.
template <typename T>
std::vector<T> npy_values(const fs::path& npy) {
  const std::string d = slurp(npy);
  if (d.size() < 10) return {};
  const size_t header = 10 + size_t(uint8_t(d[8])) + 256 * size_t(uint8_t(d[9]));
  std::vector<T> v(d.size() > header ? (d.size() - header) / sizeof(T) : 0);
  if (!v.empty()) std::memcpy(v.data(), d.data() + header, v.size() * sizeof(T));
  return v;
}

// The covered pixels' bounding box in an ids .npy (<i4, shape (H, W)): x0, y0, x1, y1 inclusive.
std::array<int, 4> covered_box(const fs::path& npy, int w, int h) {
  const std::vector<int32_t> ids = npy_values<int32_t>(npy);
  std::array<int, 4> box{w, h, -1, -1};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (ids.at(size_t(y) * size_t(w) + size_t(x)) < 0) continue;
      box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
    }
  }
  return box;
}

// The automatic camera frames the scene through the lens asked for: narrow and wide fields of
// view show the whole cube and reach to within 10% of an edge of the picture; orthographic with
// the half-height asked for shows all of it.
TEST(Cli, FramingHonoursFovyAndOrtho) {
  const fs::path cube = write("frame_cube.off", kCube);
  for (const std::string lens : {"--fovy 15", "--fovy 60", "--fovy 130", "--ortho 3"}) {
    SCOPED_TRACE(lens);
    const CliRun r = vsd("render '" + cube.string() + "' --width 200 --height 100 " + lens +
                         " --out f.png --ids f_ids.npy");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::array<int, 4> b = covered_box(scratch() / "f_ids.npy", 200, 100);
    EXPECT_GT(b[0], 0);
    EXPECT_GT(b[1], 0);
    EXPECT_LT(b[2], 199);
    EXPECT_LT(b[3], 99);
    if (lens != "--ortho 3") {
      EXPECT_TRUE(b[0] < 20 || b[1] < 10 || b[2] >= 180 || b[3] >= 90)
          << b[0] << "," << b[1] << " to " << b[2] << "," << b[3];
    }
  }
}

// Near and far beyond the depth format's precision: one warning line naming the formats that
// would do; the default format needs none.
TEST(Cli, DepthPrecisionBeyondTheFormatIsWarnedAbout) {
  const fs::path cube = write("precision_cube.off", kCube);
  const std::string view =
      "render '" + cube.string() + "' --width 64 --height 48 --near 1e-7 --far 1000 --out p.png";
  const CliRun low = vsd(view + " --depth-format float32");
  EXPECT_EQ(low.exit_code, 0) << low.err;
  EXPECT_EQ(std::count(low.err.begin(), low.err.end(), '\n'), 1) << low.err;
  EXPECT_NE(low.err.find("vsd: warning: near 1e-07 and far 1000"), std::string::npos) << low.err;
  EXPECT_NE(low.err.find("--depth-format reversed would do"), std::string::npos) << low.err;
  const CliRun fine = vsd(view);
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_TRUE(fine.err.empty()) << fine.err;
}

// --- the error contract: one line, bounded, our words; every write checked --------------------

TEST(Cli, VersionPrintsTheProjectVersion) {
  const CliRun r = vsd("--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "vsd " VSD_VERSION "\n");
}

// A size no machine has the memory for is refused before the scene is even loaded, with what it
// would need; so is one past what int32 pixel indices reach.
TEST(Cli, FrameTooLargeForMemoryIsRefusedUpFront) {
  expect_error("render /nonexistent.off --width 1000000 --height 1000000",
               {"1000000×1000000 needs", "TiB with zbuffer (12 bytes per pixel)", "is available"});
  expect_error("render --algo raycast --width 1000000 --height 1000000",
               {"with raycast (12 bytes per pixel)"});
  expect_error("bench --width 1000000 --height 1000000 --frames 1", {"1000000×1000000 needs"});
}

// Running out of memory anyway (here: an address-space limit the up-front check cannot see) is one
// line saying what was being done.
TEST(Cli, OutOfMemorySaysWhatWasBeingDone) {
#ifdef VSD_UNDER_ASAN
  GTEST_SKIP() << "AddressSanitizer needs more address space than the limit leaves";
#else
  const fs::path cube = write("oom_cube.off", kCube);
  // One thread and one malloc arena, so the address space left does not depend on the cores.
  const CliRun r = vsd_in_shell(
      "ulimit -v 400000; MALLOC_ARENA_MAX=1 ",
      "render " + cube.string() + " --width 8000 --height 8000 --threads 1 --out o.png");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(r.signalled);
  EXPECT_EQ(r.err, "vsd: error: out of memory while rendering 8000x8000\n");
#endif
}

TEST(Cli, CameraErrorsArePlainWords) {
  const std::string c = write("cam_cube.off", kCube).string();
  expect_error("render " + c + " --eye 1,1,1 --target 1,1,1",
               {"camera: eye and target are the same point"});
  expect_error("render " + c + " --eye 1,1,1 --target 1,1,1 --near 1",
               {"camera: eye and target are the same point"});
  expect_error("render " + c + " --eye 0,5,0 --target 0,0,0",
               {"camera: up", "is parallel to the view direction"});
  expect_error("render " + c + " --near 1e999", {"--near", "out of range"});
  expect_error("render " + c + " --far 1e999", {"--far", "out of range"});
  expect_error("render " + c + " --fovy nan", {"--fovy", "finite"});
  expect_error("render " + c + " --eye 1e999,0,0", {"--eye", "out of range"});
  expect_error("render " + c + " --width 99999999999999999999", {"--width", "out of range"});
  expect_error("render " + c + " --near inf", {"--near", "finite"});
  for (const std::string& e :
       std::initializer_list<std::string>{vsd("render " + c + " --near 1e999").err,
                                          vsd("render " + c + " --eye 1,1,1 --target 1,1,1").err}) {
    EXPECT_EQ(e.find("inf"), std::string::npos) << e;
  }
  // Far away but finite: no overflow makes up look parallel to the view direction.
  EXPECT_EQ(vsd("render " + c + " --eye 1e300,0,0 --target 0,0,0").err.find("parallel"),
            std::string::npos);
}

TEST(Cli, ThreadsAreCheckedInOurWordsAndClampedQuietly) {
  const std::string c = write("threads_cube.off", kCube).string();
  for (const char* bad : {"0", "-1", "1.5", "two", "99999999999999999999"}) {
    expect_error("render " + c + " --threads " + bad, {"--threads", "whole number"});
    const CliRun r = vsd("render " + c + " --threads " + bad);
    EXPECT_LT(r.err.size(), 200u) << r.err;  // no DBL_MAX in full
  }
  const CliRun many = vsd("render " + c + " --width 64 --height 48 --threads 1000 --ids many.npy");
  EXPECT_EQ(many.exit_code, 0) << many.err;
  EXPECT_EQ(many.err.find("TBB"), std::string::npos) << many.err;
  ASSERT_EQ(vsd("render " + c + " --width 64 --height 48 --threads 1 --ids one.npy").exit_code, 0);
  EXPECT_EQ(slurp(scratch() / "many.npy"), slurp(scratch() / "one.npy"));
  const CliRun bench = vsd("bench " + c + " --width 64 --height 48 --frames 1 --threads 1000");
  EXPECT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_EQ(bench.err.find("TBB"), std::string::npos) << bench.err;
}

// Whatever an exception carries, main prints one short line.
TEST(Cli, ErrorLinesAreShortAndSingle) {
  const std::string huge(100000, '7');
  for (const std::string& args : std::initializer_list<std::string>{
           "render --width " + huge, "render --eye " + huge + ",0,0", "render --option " + huge,
           "render --algo " + huge, "render /nonexistent/" + std::string(3000, 'd') + ".off",
           std::string("render --option \"$(printf 'a\\nb\\tc')\"")}) {
    const CliRun r = vsd(args);
    SCOPED_TRACE(args.substr(0, 40));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_LE(r.err.size(), 501u) << r.err.substr(0, 200);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("vsd: error: ", 0), 0u) << r.err;
    EXPECT_TRUE(std::none_of(r.err.begin(), r.err.end() - 1,
                             [](char ch) { return ch == '\t' || ch == '\r' || ch == '\n'; }));
  }
  const fs::path obj = write("huge_token.obj", "v 0 0 " + huge + "x\n");
  const CliRun r = vsd("render " + obj.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LE(r.err.size(), 501u);
  EXPECT_NE(r.err.find("..."), std::string::npos) << r.err.substr(0, 200);
}

TEST(Cli, OutputExtensionsAreCheckedBeforeRendering) {
  const std::string c = write("ext_cube.off", kCube).string();
  // A missing scene would fail later: the extension is refused first.
  expect_error("render /nonexistent.off --out x.jpg", {"--out x.jpg", ".png"});
  expect_error("render " + c + " --ids ids.png", {"--ids ids.png", ".npy"});
  expect_error("render " + c + " --depth d.txt", {"--depth d.txt", ".npy"});
  expect_error("render " + c + " --algo raycast --svg x.png", {"--svg x.png", ".svg"});
  expect_error("render " + c + " --stats s.txt", {"--stats s.txt", ".json"});
  expect_error("render " + c + " --visible-polygons v.svg", {"--visible-polygons v.svg", ".json"});
  expect_error("bench " + c + " --frames 1 --json b.csv", {"--json b.csv", ".json"});
  expect_error("algos --json a.txt", {"--json a.txt", ".json"});
  EXPECT_FALSE(fs::exists(scratch() / "x.jpg"));
  // Upper case and names without an extension are accepted.
  ASSERT_EQ(vsd("render " + c + " --width 32 --height 24 --out UPPER.PNG").exit_code, 0);
  EXPECT_EQ(slurp(scratch() / "UPPER.PNG").substr(1, 3), "PNG");
}

TEST(Cli, EveryWriteIsChecked) {
  const std::string c = write("full_cube.off", kCube).string();
  const std::string small = " --width 32 --height 24";
  for (const std::string& args : std::initializer_list<std::string>{
           "render " + c + small + " --out /dev/full", "render " + c + small + " --stats /dev/full",
           "render " + c + small + " --ids /dev/full", "algos --json /dev/full",
           "bench " + c + small + " --frames 1 --warmup 0 --json /dev/full"}) {
    expect_error(args, {"/dev/full: cannot write: No space left on device"});
  }
}

TEST(Cli, EmptyPictureWarnsWhy) {
  const std::string c = write("empty_cube.off", kCube).string();
  // A square in the plane of the default camera's view direction and up: seen exactly edge-on.
  const fs::path edge =
      write("edge_on.off", "OFF\n4 1 0\n0 -1 0\n0 1 0\n1.1 1 2\n1.1 -1 2\n4 0 1 2 3\n");
  const auto expect_warning = [](const std::string& args, const std::string& why) {
    SCOPED_TRACE(args);
    const CliRun r = vsd(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.rfind("vsd: warning: nothing is in view", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  };
  expect_warning("render " + edge.string() + " --width 64 --height 48", "edge-on");
  expect_warning("render " + c + " --width 64 --height 48 --eye 0,0,5 --target 0,0,10 --far 100",
                 "outside the view");
  const fs::path quad =
      write("away.off", "OFF\n4 1 0\n-1 -1 0\n1 -1 0\n1 1 0\n-1 1 0\n4 0 1 2 3\n");
  expect_warning("render " + quad.string() + " --width 64 --height 48 --cull back --eye 0,0,-5",
                 "culled");
  expect_warning("render " + c +
                     " --algo raycast --width 64 --height 48 --eye 0,0,5 --target 0,0,10"
                     " --far 100",
                 "");
  const CliRun seen = vsd("render " + c + " --width 64 --height 48");
  EXPECT_TRUE(seen.err.empty()) << seen.err;
  // A depth-only frame has no face ids, but its depth shows the cube: no warning.
  const CliRun depth = vsd("render " + c + " --width 64 --height 48 --option output=depth");
  EXPECT_EQ(depth.exit_code, 0) << depth.err;
  EXPECT_TRUE(depth.err.empty()) << depth.err;
}

// `-` is standard output for the JSON outputs; nothing named `-` appears.
TEST(Cli, DashWritesToStandardOutput) {
  const std::string c = write("dash_cube.off", kCube).string();
  fs::remove(scratch() / "-");
  const CliRun r = vsd("render " + c + " --width 32 --height 24 --stats -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\n  \"algorithm\": \"zbuffer\"", 0), 0u) << r.out;
  const CliRun b = vsd("bench " + c + " --width 32 --height 24 --frames 1 --json -");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(b.out.rfind("{\n  \"results\"", 0), 0u) << b.out;  // the summary line goes to stderr
  EXPECT_NE(b.err.find("median"), std::string::npos) << b.err;
  const CliRun a = vsd("algos --json -");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out.rfind("{\n  \"algorithms\"", 0), 0u) << a.out;
  EXPECT_FALSE(fs::exists(scratch() / "-"));
  expect_error("render " + c + " --stats - --out -", {"only one output can go to standard output"});
}

// Streaming (--algo scanline, which hands each row to the writers as it finishes): the same files
// as the z-buffer's whole frame.
TEST(CliStreaming, StreamedPicturesMatchTheZBuffers) {
  const int w = 320, h = 240;
  for (const std::string color : {"lambert", "ids"}) {
    SCOPED_TRACE(color);
    for (const std::string algo : {"zbuffer", "scanline"}) {
      const CliRun r = vsd("render --algo " + algo + " --color " + color + " --width 320" +
                           " --height 240 --out s_" + algo + ".png --ids s_" + algo +
                           ".npy --depth s_" + algo + "_depth.npy --stats s_" + algo + ".json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_TRUE(r.err.empty()) << r.err;
      EXPECT_NE(slurp(scratch() / ("s_" + algo + ".json")).find("\"algorithm\": \"" + algo),
                std::string::npos);
    }
    const vsd::test::Png zp = vsd::test::read_png(scratch() / "s_zbuffer.png");
    const vsd::test::Png sp = vsd::test::read_png(scratch() / "s_scanline.png");
    ASSERT_EQ(sp.width, w);
    ASSERT_EQ(sp.height, h);
    const auto zi = npy_values<int32_t>(scratch() / "s_zbuffer.npy");
    const auto si = npy_values<int32_t>(scratch() / "s_scanline.npy");
    const auto zd = npy_values<float>(scratch() / "s_zbuffer_depth.npy");
    const auto sd = npy_values<float>(scratch() / "s_scanline_depth.npy");
    ASSERT_EQ(si.size(), size_t(w * h));
    ASSERT_EQ(sd.size(), size_t(w * h));
    // The headers (format, shape) are the same bytes.
    EXPECT_EQ(slurp(scratch() / "s_scanline.npy").substr(0, 128),
              slurp(scratch() / "s_zbuffer.npy").substr(0, 128));
    size_t both = 0, agree = 0;
    for (size_t i = 0; i < si.size(); ++i) {
      if (si[i] < 0 || zi[i] < 0) continue;
      ++both;
      if (si[i] != zi[i]) continue;
      ++agree;
      // The same face: the same flat colour, and the same depth up to rounding.
      EXPECT_EQ(std::memcmp(&sp.color[i], &zp.color[i], 4), 0) << i;
      EXPECT_NEAR(sd[i], zd[i], 1e-4 * std::abs(zd[i])) << i;
    }
    ASSERT_GT(both, size_t(w * h) / 10);
    EXPECT_GE(double(agree), 0.999 * double(both));
  }
  // Streamed: no more rows in flight than the pipeline's buffers, however tall the picture.
  const CliRun tall =
      vsd("render --algo scanline --width 64 --height 3000 --out tall.png --stats tall.json");
  ASSERT_EQ(tall.exit_code, 0) << tall.err;
  const std::string stats = slurp(scratch() / "tall.json");
  const size_t at = stats.find("\"rows_held_max\": ");
  ASSERT_NE(at, std::string::npos) << stats;
  EXPECT_LE(std::stoi(stats.substr(at + 17)), 256) << stats;
}

TEST(CliStreaming, ExplainRowPicksTheRow) {
  const CliRun r = vsd(
      "render --algo scanline --width 80 --height 60 --out e.png --explain ex_row --explain-row 7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(slurp(scratch() / "ex_row" / "scanline_row.txt").find("scan line 7 of 60"),
            std::string::npos);
  expect_error("render --algo scanline --width 80 --height 60 --explain-row 60",
               {"--explain-row 60", "0..59"});
  expect_error("render --algo scanline --explain-row -1", {"--explain-row"});
}

// Depth colouring needs the whole frame's depth range: the scanline renders the whole frame then.
TEST(CliStreaming, DepthColourRendersTheWholeFrame) {
  const CliRun r = vsd("render --algo scanline --color depth --width 96 --height 64 --out sd.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const vsd::test::Png p = vsd::test::read_png(scratch() / "sd.png");
  EXPECT_EQ(p.width, 96);
  EXPECT_EQ(p.height, 64);
}

TEST(CliStreaming, WritesAreCheckedAndEmptyPicturesWarned) {
  const std::string c = write("stream_cube.off", kCube).string();
  const std::string args = "render " + c + " --algo scanline --width 2000 --height 1500";
  expect_error(args + " --out /dev/full", {"/dev/full: cannot write: No space left on device"});
  expect_error(args + " --ids /dev/full", {"/dev/full: cannot write: No space left on device"});
  // A failed render leaves no half-written picture.
  fs::remove(scratch() / "half.png");
  expect_error(args + " --out half.png --depth /dev/full", {"/dev/full: cannot write"});
  EXPECT_FALSE(fs::exists(scratch() / "half.png"));
  const CliRun r = vsd("render " + c +
                       " --algo scanline --width 64 --height 48 --eye 0,0,5 --target 0,0,10"
                       " --far 100 --out away.png");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.rfind("vsd: warning: nothing is in view", 0), 0u) << r.err;
}

}  // namespace
