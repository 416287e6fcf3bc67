// What a load may read (vsd::LoadOptions, src/scene/io/files): regular files only, of bounded
// size, and files a scene refers to only inside the allowed folders.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "test_util.hpp"
#include "vsd/io.hpp"

namespace fs = std::filesystem;

namespace {

using vsd::test::error_of;
using vsd::test::expect_contains;

constexpr const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
constexpr const char* kRedMtl = "newmtl red\nKd 1 0 0\n";
constexpr const char* kTriangleOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

class FileAccessTest : public vsd::test::ScratchDirTest {
 protected:
  vsd::Scene load(const std::string& path, const vsd::LoadOptions& options = {}) {
    return vsd::load_scene(path, options);
  }
  std::string root() const { return dir_.string(); }
};

TEST_F(FileAccessTest, MtllibInsideTheFolderIsRead) {
  write("scene/red.mtl", kRedMtl);
  const std::string obj = write("scene/m.obj", std::string("mtllib red.mtl\n") + kTriangleObj);
  const vsd::Scene s = load(obj);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].base_color, glm::vec3(1, 0, 0));
}

TEST_F(FileAccessTest, MtllibOutsideTheFolderIsRefused) {
  write("red.mtl", kRedMtl);
  const std::string obj = write("scene/m.obj", std::string("mtllib ../red.mtl\n") + kTriangleObj);
  const std::string message = error_of([&] { load(obj); });
  expect_contains(message, obj + ":1: mtllib: '../red.mtl' is outside the scene's folder");
  expect_contains(message, "--allow-path");
  // Absolute paths, devices and system files alike.
  for (const char* target : {"/etc/passwd", "/dev/zero", "/proc/self/mem"}) {
    const std::string o =
        write("scene/abs.obj", "mtllib " + std::string(target) + "\n" + kTriangleObj);
    expect_contains(error_of([&] { load(o); }), std::string(target) + "' is outside");
  }
}

TEST_F(FileAccessTest, AllowedFoldersWidenWhatMayBeRead) {
  write("shared/red.mtl", kRedMtl);
  const std::string obj =
      write("scene/m.obj", std::string("mtllib ../shared/red.mtl\n") + kTriangleObj);
  vsd::LoadOptions options;
  options.allowed_folders = {root() + "/shared"};
  EXPECT_EQ(load(obj, options).materials[1].base_color, glm::vec3(1, 0, 0));
  options.allowed_folders = {"/"};
  EXPECT_EQ(load(obj, options).materials[1].base_color, glm::vec3(1, 0, 0));
  // A folder whose name merely starts like the allowed one is not inside it.
  write("shared2/red.mtl", kRedMtl);
  const std::string obj2 =
      write("scene/m2.obj", std::string("mtllib ../shared2/red.mtl\n") + kTriangleObj);
  options.allowed_folders = {root() + "/shared"};
  expect_contains(error_of([&] { load(obj2, options); }), "is outside");
}

TEST_F(FileAccessTest, SymbolicLinkOutOfTheFolderIsRefused) {
  write("secret/red.mtl", kRedMtl);
  const std::string obj = write("scene/m.obj", std::string("mtllib red.mtl\n") + kTriangleObj);
  fs::create_symlink(dir_ / "secret/red.mtl", dir_ / "scene/red.mtl");
  expect_contains(error_of([&] { load(obj); }), "'red.mtl' is outside");
  // A folder symlinked in is outside too.
  fs::create_directory_symlink(dir_ / "secret", dir_ / "scene/lib");
  const std::string obj2 =
      write("scene/m2.obj", std::string("mtllib lib/red.mtl\n") + kTriangleObj);
  expect_contains(error_of([&] { load(obj2); }), "'lib/red.mtl' is outside");
}

TEST_F(FileAccessTest, SceneJsonMeshesFollowTheSameRule) {
  write("meshes/t.off", kTriangleOff);
  const std::string json =
      write("scene/s.json", R"({"meshes": {"t": "../meshes/t.off"}, "objects": [{"mesh": "t"}]})");
  expect_contains(error_of([&] { load(json); }),
                  json + ": meshes.t: '../meshes/t.off' is outside the scene's folder");
  vsd::LoadOptions options;
  options.allowed_folders = {root() + "/meshes"};
  EXPECT_EQ(load(json, options).meshes.size(), 1u);
  // The rule is the root scene's: a mesh in an allowed folder may not reach further out.
  write("other/red.mtl", kRedMtl);
  write("meshes/m.obj", std::string("mtllib ../other/red.mtl\n") + kTriangleObj);
  const std::string json2 =
      write("scene/s2.json", R"({"meshes": {"m": "../meshes/m.obj"}, "objects": [{"mesh": "m"}]})");
  expect_contains(error_of([&] { load(json2, options); }), "'../other/red.mtl' is outside");
}

TEST_F(FileAccessTest, OnlyRegularFilesAreRead) {
  const std::string fifo = (dir_ / "pipe.off").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO with no writer would block forever; it must be refused at once.
  const auto start = std::chrono::steady_clock::now();
  expect_contains(error_of([&] { load(fifo); }), fifo + ": cannot read: a FIFO, not a file");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));

  fs::create_directories(dir_ / "folder.obj");
  expect_contains(error_of([&] { load((dir_ / "folder.obj").string()); }), "a directory");

  // An mtllib naming a FIFO inside the folder: refused, not waited on.
  ASSERT_EQ(::mkfifo((dir_ / "pipe.mtl").c_str(), 0600), 0);
  const std::string obj = write("m.obj", std::string("mtllib pipe.mtl\n") + kTriangleObj);
  expect_contains(error_of([&] { load(obj); }), "pipe.mtl: cannot read: a FIFO, not a file");

  // A device symlinked into the folder.
  fs::create_symlink("/dev/zero", dir_ / "zero.mtl");
  vsd::LoadOptions any;
  any.allowed_folders = {"/"};
  const std::string obj2 = write("m2.obj", std::string("mtllib zero.mtl\n") + kTriangleObj);
  expect_contains(error_of([&] { load(obj2, any); }), "a character device, not a file");
}

TEST_F(FileAccessTest, FilesOverTheSizeLimitAreRefused) {
  const std::string off = write("t.off", kTriangleOff);
  vsd::LoadOptions options;
  const uint64_t size = std::string(kTriangleOff).size();
  options.max_file_bytes = size - 1;
  expect_contains(error_of([&] { load(off, options); }),
                  off + ": is " + std::to_string(size) + " bytes, over the limit of " +
                      std::to_string(size - 1) + " bytes per file");
  options.max_file_bytes = size;
  EXPECT_EQ(load(off, options).meshes.size(), 1u);
}

TEST_F(FileAccessTest, MissingFileNamesTheReason) {
  const std::string path = (dir_ / "none.off").string();
  expect_contains(error_of([&] { load(path); }), path + ": cannot open: No such file or directory");
}

}  // namespace

namespace {

TEST_F(FileAccessTest, FacesOverTheLimitAreRefused) {
  // A small scene JSON placing one mesh many times: the faces counted are every object's.
  write("t.off", kTriangleOff);
  std::string objects;
  for (int i = 0; i < 1000; ++i) objects += std::string(i ? ", " : "") + R"({"mesh": "t"})";
  const std::string json =
      write("s.json", R"({"meshes": {"t": "t.off"}, "objects": [)" + objects + "]}");
  vsd::LoadOptions options;
  options.max_faces = 999;
  expect_contains(error_of([&] { load(json, options); }),
                  json +
                      ": the scene has 1000 faces (every object's, shared meshes counted per "
                      "object), over the limit of 999 (LoadOptions::max_faces)");
  options.max_faces = 1000;
  EXPECT_EQ(load(json, options).face_count(), 1000u);
}

TEST(SceneLimits, FaceIdsMustFitInt32) {
  // 2^20 faces placed 2^11 + 1 times: 2^31 + 2^20 faces, more than int32 face ids can number.
  vsd::Scene scene;
  vsd::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (int f = 0; f < (1 << 20); ++f) mesh.add_face({0, 1, 2});
  scene.meshes.push_back(std::move(mesh));
  scene.objects.resize((1 << 11) + 1);
  expect_contains(error_of([&] { vsd::validate(scene); }),
                  "the scene has 2148532224 faces (every object's, shared meshes counted per "
                  "object); face ids allow at most 2147483647");
  scene.objects.resize((1 << 11) - 1);
  EXPECT_NO_THROW(vsd::validate(scene));
}

TEST_F(FileAccessTest, ValidationErrorsNameTheFile) {
  // validate() speaks of "mesh 0"; from load_scene the message must also name the file.
  const std::string json =
      write("s.json", R"({"meshes": {"t": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], )"
                      R"("faces": [[0, 1, 2]]}}, "objects": [{"mesh": "t"}], "light": )"
                      R"({"direction": [0, 0, 0]}})");
  const std::string message = error_of([&] { load(json); });
  EXPECT_EQ(message.rfind(json + ": ", 0), 0u) << message;
}

}  // namespace
