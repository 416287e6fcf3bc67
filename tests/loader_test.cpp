// Mesh loaders (OFF, OBJ, PLY, STL, glTF) and vsd::validate: face order and polygons kept, and
// every kind of bad input ends in a vsd::Error that names the file and the element.
#include <gtest/gtest.h>

#include <unistd.h>
#include "test_util.hpp"

#include <algorithm>
#include <bit>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace fs = std::filesystem;

namespace {

using vsd::test::error_of;
using vsd::test::expect_contains;

// A bad file: its text, then what the message must say after "<path>" (line and reason).
struct BadInput {
  std::string text, expected;
};

class LoaderTest : public vsd::test::ScratchDirTest {
 protected:
  // Each case, written to a file with extension `ext`, fails to load with the expected message.
  void expect_rejected(const std::string& ext, const std::vector<BadInput>& cases);
};

std::vector<uint32_t> face(const vsd::Mesh& m, size_t f) {
  return {m.indices.begin() + m.face_offsets[f], m.indices.begin() + m.face_offsets[f + 1]};
}

vsd::Mesh load(const std::string& path) {
  std::vector<vsd::Material> materials{vsd::Material{}};
  return vsd::load_mesh(path, materials);
}

void LoaderTest::expect_rejected(const std::string& ext, const std::vector<BadInput>& cases) {
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text);
    const std::string path = write("bad" + std::to_string(i) + ext, cases[i].text);
    expect_contains(error_of([&] { load(path); }), path + cases[i].expected);
  }
}

constexpr const char* kMeshDir = VSD_MESH_DIR;

// --- OFF ---------------------------------------------------------------------------------------

TEST_F(LoaderTest, OffKeepsPolygonsAndFileOrder) {
  const std::string path = write("poly.off",
                                 "OFF\n"
                                 "# a quad, a triangle and a pentagon\n"
                                 "6 3 0\n"
                                 "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 2 0\n-1 0.5 0\n"
                                 "4 0 1 2 3\n"
                                 "3 3 2 4\n"
                                 "5 0 3 4 5 1\n");
  const vsd::Mesh m = load(path);
  ASSERT_EQ(m.face_count(), 3u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(m, 1), (std::vector<uint32_t>{3, 2, 4}));
  EXPECT_EQ(face(m, 2), (std::vector<uint32_t>{0, 3, 4, 5, 1}));
  EXPECT_EQ(m.positions.size(), 6u);
  EXPECT_EQ(m.positions[4], glm::vec3(0.5f, 2.0f, 0.0f));
  EXPECT_EQ(m.face_material, (std::vector<uint32_t>{0, 0, 0}));
  EXPECT_EQ(m.name, path);
  EXPECT_EQ(m.degenerate_faces, 0u);
}

TEST_F(LoaderTest, OffSkipsCommentsColoursAndNormals) {
  // Counts on the header line, vertex colours (RGBA), face colours (RGB and a colour-map index),
  // comments after values, blank lines and CRLF line ends.
  const vsd::Mesh coff = load(write("c.off",
                                    "COFF 4 2 0\r\n"
                                    "\r\n"
                                    "0 0 0 1 0 0 1 # red\r\n"
                                    "1 0 0 0 1 0 1\r\n"
                                    "1 1 0 0 0 1 1\r\n"
                                    "0 1 0 1 1 1 1\r\n"
                                    "3 0 1 2 0.9 0 0\r\n"
                                    "3 0 2 3 7\r\n"));
  ASSERT_EQ(coff.face_count(), 2u);
  EXPECT_EQ(face(coff, 1), (std::vector<uint32_t>{0, 2, 3}));
  EXPECT_EQ(coff.positions[2], glm::vec3(1, 1, 0));

  const vsd::Mesh noff = load(write("n.off",
                                    "NOFF\n3 1 0\n"
                                    "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n"
                                    "3 0 1 2\n"));
  EXPECT_EQ(noff.face_count(), 1u);
  EXPECT_EQ(noff.positions[1], glm::vec3(1, 0, 0));
}

TEST_F(LoaderTest, OffUpperCaseExtensionAndLoadScene) {
  const std::string path = write("tri.OFF", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].kind, vsd::Object::Kind::kMesh);
  EXPECT_EQ(s.objects[0].mesh, 0u);
  EXPECT_EQ(s.objects[0].transform, glm::mat4(1.0f));
  EXPECT_FALSE(s.objects[0].material.has_value());
  EXPECT_EQ(s.face_count(), 1u);
  EXPECT_EQ(s.materials.size(), 1u);
}

TEST_F(LoaderTest, OffRejectsBadInput) {
  // Lines: 1 header, 2 counts, 3-6 vertices 0-3, 7-8 faces 0-1.
  expect_rejected(".off",
                  {
                      {"OFx\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":1: not an OFF file (header 'OFx')"},
                      {"", ":1: not an OFF file (no header)"},
                      {"4OFF\n1 0 0\n0 0 0 0\n", ":1: '4OFF' (4-D or n-D OFF) is not supported"},
                      {"OFF BINARY\n", ":1: binary OFF is not supported"},
                      {"OFF\n4 two 0\n", ":2: expected the counts 'vertices faces [edges]'"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 4\n",
                       ":8: face 1 index 4 out of range (0..3)"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 -1 2\n",
                       ":8: face 1 index -1 out of range (0..3)"},
                      {"OFF\n4 2 0\n0 0 0\nnan 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":4: vertex 1 has a non-finite coordinate ('nan')"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 -inf 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":5: vertex 2 has a non-finite coordinate ('-inf')"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1e999 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":6: vertex 3 has a coordinate beyond the float range ('1e999')"},
                      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 -1e39 0\n3 0 1 2\n",
                       ":5: vertex 2 has a coordinate beyond the float range ('-1e39')"},
                      {"OFF\n4 2 0\n0 0 0\n1 O 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":4: vertex 1: 'O' is not a number"},
                      {"OFF\n4 2 0\n0 0 0\n1 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":4: vertex 1 has 2 coordinates (needs 3)"},
                      {"OFF\n4 2 0\n0 0 0 7\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n",
                       ":3: vertex 0 has more than 3 coordinates"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n",
                       ":4: unexpected end of file: expected 4 vertices, found 2"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
                       ":7: unexpected end of file: expected 2 faces, found 1"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n2 0 1\n",
                       ":8: face 1 has 2 corners (a face needs at least 3)"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2\n3 0 2 1\n",
                       ":7: face 0 has 3 of its 4 corner indices"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1.5 2\n",
                       ":8: face 1: '1.5' is not a vertex index"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\nfour 0 1 2 3\n3 0 2 1\n",
                       ":7: face 0: 'four' is not a corner count"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 0.5 0.5\n3 0 2 1\n",
                       ":7: face 0 has 2 values after its 4 corner indices"},
                      {"OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n3 1 2 3\n",
                       ":9: unexpected content after the last face"},
                  });
}

TEST_F(LoaderTest, OffCountsDegenerateFacesAndKeepsThem) {
  // Face 1 repeats a corner, face 2 is collinear, face 3 is fine.
  const vsd::Mesh m = load(write("degenerate.off",
                                 "OFF\n4 4 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n"
                                 "3 0 1 3\n3 0 1 1\n3 0 1 2\n4 0 1 3 1\n"));
  EXPECT_EQ(m.face_count(), 4u);
  EXPECT_EQ(m.degenerate_faces, 3u);
}

TEST_F(LoaderTest, ArmadilloLoads) {
  const std::string path = std::string(kMeshDir) + "/armadillo.off";
  if (!fs::exists(path)) GTEST_SKIP() << "CGAL meshes not unpacked in " << kMeshDir;
  const vsd::Scene s = vsd::load_scene(path);
  ASSERT_EQ(s.meshes.size(), 1u);
  const vsd::Mesh& m = s.meshes[0];
  EXPECT_EQ(m.face_count(), 52000u);
  EXPECT_EQ(m.positions.size(), 26002u);
  EXPECT_EQ(m.indices.size(), 3u * 52000u);
  // The first vertex line of the file.
  EXPECT_EQ(m.positions[0], glm::vec3(-52.9283f, 67.3194f, -57.6314f));
}

TEST_F(LoaderTest, EveryCgalOffMeshLoadsOrFailsClearly) {
  if (!fs::exists(kMeshDir)) GTEST_SKIP() << "CGAL meshes not unpacked in " << kMeshDir;
  size_t loaded = 0;
  for (const auto& entry : fs::directory_iterator(kMeshDir)) {
    if (entry.path().extension() != ".off") continue;
    SCOPED_TRACE(entry.path().string());
    if (entry.path().filename() == "prim.off") {
      // Its header declares 7 faces but the file has 8: not silently cut short.
      expect_contains(error_of([&] { load(entry.path().string()); }),
                      "prim.off:24: unexpected content after the last face");
      continue;
    }
    EXPECT_GT(load(entry.path().string()).face_count(), 0u);
    ++loaded;
  }
  EXPECT_GT(loaded, 100u);
}

// --- OBJ ---------------------------------------------------------------------------------------

TEST_F(LoaderTest, ObjKeepsPolygonsFileOrderAndMaterialRuns) {
  write("m.mtl",
        "newmtl red\nKd 1 0 0\nd 0.5\n"
        "newmtl blue\nKd 0 0 1\nTr 0.25\n"
        "newmtl grey\nKd 0.5\n");
  const std::string path = write("m.obj",
                                 "mtllib m.mtl\n"
                                 "o thing\ng part\ns 1\n"
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 2 0\n"
                                 "f 1 2 3 4\n"  // 0: quad, default material
                                 "usemtl blue\n"
                                 "f 4 3 5\n"      // 1: blue
                                 "f 1 2 3 4 5\n"  // 2: blue, pentagon
                                 "usemtl red\n"
                                 "f 1 2 3 4\n"  // 3: red, quad
                                 "usemtl blue\n"
                                 "f 3 4 5\n"  // 4: blue again
                                 "usemtl unknown\n"
                                 "f 1 2 3\n");  // 5: defined by no library
  std::vector<vsd::Material> materials{vsd::Material{}};
  const vsd::Mesh m = vsd::load_mesh(path, materials);
  ASSERT_EQ(m.face_count(), 6u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(m, 1), (std::vector<uint32_t>{3, 2, 4}));
  EXPECT_EQ(face(m, 2), (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(face(m, 3), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(m, 4), (std::vector<uint32_t>{2, 3, 4}));
  // Materials are appended in the order of first use.
  ASSERT_EQ(materials.size(), 4u);
  EXPECT_EQ(materials[1].name, "blue");
  EXPECT_EQ(materials[1].base_color, glm::vec3(0, 0, 1));
  EXPECT_FLOAT_EQ(materials[1].opacity, 0.75f);
  EXPECT_EQ(materials[2].name, "red");
  EXPECT_EQ(materials[2].base_color, glm::vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(materials[2].opacity, 0.5f);
  EXPECT_EQ(materials[3].name, "unknown");
  EXPECT_EQ(materials[3].base_color, vsd::Material{}.base_color);
  EXPECT_EQ(m.face_material, (std::vector<uint32_t>{0, 1, 1, 2, 1, 3}));
}

TEST_F(LoaderTest, ObjCornerFormsAndRelativeIndices) {
  const vsd::Mesh m = load(write("forms.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\n"
                                 "vn 0 0 1\n"
                                 "f 1/1 2/2 3/3\n"
                                 "f 1/1/1 3/3/1 4/2/1\n"
                                 "f 2//1 3//1 4//1\n"
                                 "f -4 -3 -2 -1\n"
                                 "f -4/-3/-1 -3/-2/-1 -1/-1/-1\n"));
  ASSERT_EQ(m.face_count(), 5u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(face(m, 1), (std::vector<uint32_t>{0, 2, 3}));
  EXPECT_EQ(face(m, 2), (std::vector<uint32_t>{1, 2, 3}));
  EXPECT_EQ(face(m, 3), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(m, 4), (std::vector<uint32_t>{0, 1, 3}));
}

TEST_F(LoaderTest, ObjMissingMtlFallsBackContinuationsAndForwardReferences) {
  // A missing library is no error; '\' continues a statement; positive indices may point forward.
  std::vector<vsd::Material> materials{vsd::Material{}};
  const vsd::Mesh m = vsd::load_mesh(write("fallback.obj",
                                           "mtllib missing.mtl\n"
                                           "usemtl wood\n"
                                           "f 1 2 \\\n 3 4\n"
                                           "v 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0\nv 0 1 0\n"),
                                     materials);
  ASSERT_EQ(m.face_count(), 1u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{0, 1, 2, 3}));
  ASSERT_EQ(materials.size(), 2u);
  EXPECT_EQ(materials[1].name, "wood");
  EXPECT_EQ(m.face_material[0], 1u);
}

TEST_F(LoaderTest, ObjRejectsBadInput) {
  // Lines 1-4: vertices 1-4; line 5: face 0; line 6: face 1 (the bad one unless said otherwise).
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  expect_rejected(
      ".obj",
      {
          {v + "f 1 3 5\n", ":6: face 1 index 5 out of range (1..4)"},
          {v + "f 1 3 9 2\nf 1 2 3\n", ":6: face 1 index 9 out of range (1..4)"},
          {"vt 0 0\n" + v + "f 1/2 2/1 3/1\n", ":7: face 1 texture index 2 out of range (1..1)"},
          {v + "f 1//1 2//1 3//1\n", ":6: face 1 normal index 1 out of range (there are none)"},
          {v + "f 0 1 2\n", ":6: face 1: index 0 is not valid (OBJ counts from 1)"},
          {v + "f -5 1 2\n",
           ":6: face 1: relative index -5 reaches before the first one (4 so far)"},
          // Found by the fuzzer: negating the most negative int64 overflowed.
          {v + "f -9223372036854775808 1 2\n",
           ":6: face 1: relative index -9223372036854775808 reaches before the first one (4 so "
           "far)"},
          {v + "f 1 2.5 3\n", ":6: face 1: '2.5' is not an integer index"},
          {v + "f 1/2/3/4 2 3\n", ":6: face 1: '1/2/3/4' is not a corner"},
          {v + "f 1 2\n", ":6: face 1 has 2 corners (a face needs at least 3)"},
          {"v 0 0 0\nv nan 0 0\n", ":2: vertex 2 has a non-finite coordinate ('nan')"},
          {"v 0 0 0\nv 1 inf 0\n", ":2: vertex 2 has a non-finite coordinate ('inf')"},
          {"v 0 0 0\nv 1 0 1e39\n",
           ":2: vertex 2 has a coordinate beyond the float range ('1e39')"},
          {"v 0 0 0\nv 1 x 0\n", ":2: vertex 2: 'x' is not a number"},
          {"v 0 0 0\nv 1 0\n", ":2: vertex 2 has 2 coordinates (needs 3)"},
          {v + "l 1 2\n", ":6: lines ('l') are not supported"},
          {v + "p 1\n", ":6: points ('p') are not supported"},
          {v + "curv 0 1 1 2\n", ":6: free-form geometry ('curv') is not supported"},
          {v + "vx 1 2 3\n", ":6: unknown statement 'vx'"},
          {v + "vn 0 1\n", ":6: vn has 2 values (needs 3)"},
      });
}

TEST_F(LoaderTest, ObjRejectsBadMtl) {
  const std::string mtl = write("bad.mtl", "newmtl a\nKd 1 x 0\n");
  const std::string obj = write("uses.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_contains(error_of([&] { load(obj); }), mtl + ":2: Kd: 'x' is not a finite number");
  const std::string mtl2 = write("bad2.mtl", "newmtl a\nd 1.5\n");
  const std::string obj2 =
      write("uses2.obj", "mtllib bad2.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_contains(error_of([&] { load(obj2); }), mtl2 + ":2: opacity must be in [0, 1]");
  // Both used to pass silently.
  const std::vector<BadInput> cases = {
      {"newmtl a\nKd 2 0.5 0\n", ":2: Kd must be in [0, 1]"},
      {"newmtl a\nKd 0.5 -0.1 0\n", ":2: Kd must be in [0, 1]"},
      {"newmtl a\nKd 0.5\nwhatever 1\n", ":3: unknown statement 'whatever'"},
      {std::string("\x7f"
                   "ELF\x02\x01\x01",
                   7) +
           "\n",
       ":1: unknown statement '?ELF?\?\?'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string m = write("case" + std::to_string(i) + ".mtl", cases[i].text);
    const std::string o =
        write("case" + std::to_string(i) + ".obj",
              "mtllib case" + std::to_string(i) + ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_contains(error_of([&] { load(o); }), m + cases[i].expected);
  }
  // What real MTL files carry besides Kd, d and Tr is read past.
  write("full.mtl",
        "newmtl a\nNs 96\nKa 1 1 1\nKd 0.6 0.6 0.6\nKs 0.5 0.5 0.5\nKe 0 0 0\nNi 1.45\n"
        "d 1\nillum 2\nmap_Kd tex.png\nmap_Bump -bm 1 n.png\nPr 0.5\n");
  const std::string ok = write("full.obj", "mtllib full.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NO_THROW(load(ok));
}

// --- PLY ---------------------------------------------------------------------------------------

// Lines: 1-9 header, 10-13 vertices 0-3, 14-15 faces 0-1.
std::string ply(const std::string& vertices, const std::string& faces, int nv = 4, int nf = 2,
                const std::string& format = "ascii") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n" + vertices +
         faces;
}

const std::string kPlyVertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

// The same quad and triangle in binary, little- or big-endian.
std::string binary_ply(bool little, int bad_index = 0) {
  std::string data;
  auto put = [&](const void* p, size_t n) {
    std::string bytes(static_cast<const char*>(p), n);
    if (little != (std::endian::native == std::endian::little)) {
      std::reverse(bytes.begin(), bytes.end());
    }
    data += bytes;
  };
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 1.f, 1.f, 0.f, 0.f, 1.f, 0.f}) put(&v, 4);
  const std::vector<std::vector<int32_t>> faces = {{0, 1, 2, 3}, {3, 2, bad_index ? bad_index : 0}};
  for (const auto& f : faces) {
    const uint8_t n = static_cast<uint8_t>(f.size());
    put(&n, 1);
    for (int32_t i : f) put(&i, 4);
  }
  return ply(data, "", 4, 2, little ? "binary_little_endian" : "binary_big_endian");
}

TEST_F(LoaderTest, PlyKeepsPolygonsAndOrder) {
  const vsd::Mesh m = load(write("quad.ply", ply(kPlyVertices, "4 0 1 2 3\n3 3 2 0\n")));
  ASSERT_EQ(m.face_count(), 2u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(face(m, 1), (std::vector<uint32_t>{3, 2, 0}));
  EXPECT_EQ(m.positions[2], glm::vec3(1, 1, 0));
  EXPECT_EQ(m.face_material, (std::vector<uint32_t>{0, 0}));
  for (bool little : {true, false}) {
    const vsd::Mesh b = load(write(little ? "le.ply" : "be.ply", binary_ply(little)));
    EXPECT_EQ(b.positions, m.positions);
    EXPECT_EQ(b.indices, m.indices);
    EXPECT_EQ(b.face_offsets, m.face_offsets);
  }
}

TEST_F(LoaderTest, PlySkipsOtherPropertiesAndElements) {
  const vsd::Mesh m = load(write("extra.ply",
                                 "ply\nformat ascii 1.0\ncomment made by hand\n"
                                 "element vertex 3\nproperty double x\nproperty double y\n"
                                 "property double z\nproperty uchar red\nproperty int id\n"
                                 "element face 1\nproperty list uchar int vertex_indices\n"
                                 "property list uchar float texcoord\n"
                                 "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                                 "end_header\n"
                                 "0 0 0 255 7\n1 0 0 0 8\n0 1 0 9 9\n"
                                 "3 2 1 0 6 0 0 1 0 0 1\n"
                                 "0 1\n"));
  ASSERT_EQ(m.face_count(), 1u);
  EXPECT_EQ(face(m, 0), (std::vector<uint32_t>{2, 1, 0}));
  EXPECT_EQ(m.positions[2], glm::vec3(0, 1, 0));
}

TEST_F(LoaderTest, PlyRejectsBadInput) {
  const std::string faces = "4 0 1 2 3\n3 0 2 1\n";
  expect_rejected(
      ".ply",
      {
          {ply(kPlyVertices, "4 0 1 2 3\n3 0 2 9\n"), ":15: face 1 index 9 out of range (0..3)"},
          {ply(kPlyVertices, "4 0 1 2 3\n3 0 -2 1\n"), ":15: face 1 index -2 out of range (0..3)"},
          {ply("0 0 0\n1 0 0\n1 nan 0\n0 1 0\n", faces),
           ":12: vertex 2 has a non-finite coordinate (y = nan)"},
          {ply("0 0 0\n1 0 0\n1 1 0\n0 1 1e39\n", faces),
           ":13: vertex 3 has a coordinate beyond the float range (z = 1e+39)"},
          // Which x the data means would be a guess (it used to take the last silently).
          {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float x\n"
           "property float y\nproperty float z\nend_header\n",
           ":5: element 'vertex' has a second property named 'x'"},
          {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement vertex 3\n",
           ":5: a second element named 'vertex'"},
          {ply("0 0 0\n1 0 0\n1 1 0\n0 inf 0\n", faces),
           ":13: vertex 3 has a non-finite coordinate (y = inf)"},
          {ply(kPlyVertices, "4 0 1 2 3\n2 0 1\n"),
           ":15: face 1 has 2 corners (a face needs at least 3)"},
          {ply("0 0 0\n1 abc 0\n1 1 0\n0 1 0\n", faces), ":11: vertex 1 y: 'abc' is not a number"},
          {ply(kPlyVertices, "4 0 1 2 3\n3 0 1\n"),
           ":15: face 1 vertex_indices is missing (the line ends early)"},
          {ply(kPlyVertices, "4 0 1 2 3\n3 0 1 2 7\n"),
           ":15: face 1 has more values than the header declares"},
          {ply("0 0 0\n1 0 0\n", ""),
           ":11: unexpected end of file: expected 4 vertex records, found 2"},
          {ply(kPlyVertices, faces + "3 0 1 2\n"),
           ":16: unexpected content after the last element"},
          {ply(kPlyVertices, "", 4, 0), ": has no faces"},
          {"ply\nformat ascii 1.0\nelement vertex banana\n",
           ":3: expected 'element NAME COUNT', got 'element vertex banana'"},
          {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
           ":4: unexpected end of file in the header (no end_header)"},
          {"plx\n", ":1: not a PLY file (first line 'plx')"},
          {ply(kPlyVertices, faces, 4, 2, "binary"), ":2: unknown format 'binary'"},
          {binary_ply(true, 9), ": face 1 index 9 out of range (0..3) (at byte "},
          {binary_ply(false).substr(0, binary_ply(false).size() - 2),
           ": unexpected end of file in face 1 vertex_indices (at byte "},
      });
}

// --- STL, glTF (more in gltf_stl_test.cpp) ---------------------------------------------------

TEST_F(LoaderTest, StlKeepsTrianglesInOrder) {
  const vsd::Mesh m = load(write("two.stl",
                                 "solid two\n"
                                 "facet normal 0 0 1\nouter loop\n"
                                 "vertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
                                 "endloop\nendfacet\n"
                                 "facet normal 0 0 1\nouter loop\n"
                                 "vertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
                                 "endloop\nendfacet\n"
                                 "endsolid two\n"));
  ASSERT_EQ(m.face_count(), 2u);
  ASSERT_EQ(m.positions.size(), 6u);
  EXPECT_EQ(m.positions[face(m, 1)[2]], glm::vec3(0, 1, 0));
}

TEST_F(LoaderTest, GltfMalformedNamesTheFile) {
  const std::string path = write("broken.gltf", R"({"asset":{"version":"2.0"},"nodes":[{)");
  expect_contains(error_of([&] { load(path); }), path + ": ");
}

// --- any format --------------------------------------------------------------------------------

TEST_F(LoaderTest, MissingFile) {
  for (const char* ext : {".off", ".obj", ".ply", ".stl", ".gltf", ".json"}) {
    const std::string path = (dir_ / (std::string("nope") + ext)).string();
    EXPECT_EQ(error_of([&] { vsd::load_scene(path); }),
              path + ": cannot open: No such file or directory");
  }
}

TEST_F(LoaderTest, UnknownFormat) {
  const std::string path = write("mesh.xyz", "whatever");
  EXPECT_EQ(error_of([&] { vsd::load_scene(path); }),
            path + ": unknown format '.xyz' (known: .obj .off .ply .stl .gltf .glb .json)");
  const std::string bare = write("mesh", "whatever");
  expect_contains(error_of([&] { vsd::load_scene(bare); }), bare + ": unknown format");
}

TEST_F(LoaderTest, MeshWithoutFacesIsAnError) {
  const std::string path = write("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(error_of([&] { load(path); }), path + ": has no faces");
}

// --- validate ----------------------------------------------------------------------------------

vsd::Scene one_triangle() {
  vsd::Scene s;
  vsd::Mesh m;
  m.name = "tri";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.add_face({0, 1, 2});
  s.meshes.push_back(m);
  s.objects.emplace_back();
  return s;
}

TEST_F(LoaderTest, ValidateAcceptsAGoodScene) { EXPECT_NO_THROW(vsd::validate(one_triangle())); }

TEST_F(LoaderTest, ValidateNamesTheBadElement) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    void (*break_it)(vsd::Scene&);
    const char* expected;
  };
  const std::vector<Case> cases = {
      {[](vsd::Scene& s) { s.meshes[0].positions[1].y = std::numeric_limits<float>::infinity(); },
       "mesh 0 'tri': vertex 1 has a non-finite coordinate"},
      {[](vsd::Scene& s) { s.meshes[0].indices[2] = 3; },
       "mesh 0 'tri': face 0 index 3 out of range (0..2)"},
      {[](vsd::Scene& s) {
         s.meshes[0].add_face({0, 1});
       },
       "mesh 0 'tri': face 1 has 2 corners (a face needs at least 3)"},
      {[](vsd::Scene& s) { s.meshes[0].face_offsets.back() = 2; },
       "mesh 0 'tri': face offsets do not span the 3 indices"},
      {[](vsd::Scene& s) { s.meshes[0].face_material[0] = 1; },
       "mesh 0 'tri': face 0 material 1 out of range (0..0)"},
      {[](vsd::Scene& s) { s.meshes[0].face_material.clear(); },
       "mesh 0 'tri': has 0 face materials for 1 faces"},
      {[](vsd::Scene& s) { s.objects[0].mesh = 1; }, "object 0: mesh 1 out of range (0..0)"},
      {[](vsd::Scene& s) { s.objects[0].material = 4; },
       "object 0: material 4 out of range (0..0)"},
      {[](vsd::Scene& s) { s.objects[0].transform[3][1] = std::numeric_limits<float>::infinity(); },
       "object 0: transform is not finite"},
      {[](vsd::Scene& s) {
         vsd::Object o;
         o.kind = vsd::Object::Kind::kSphere;
         o.sphere.radius = -1;
         s.objects.push_back(o);
       },
       "object 1: sphere radius must be finite and > 0"},
      {[](vsd::Scene& s) { s.materials[0].opacity = 2; },
       "material 0 'default': opacity must be in [0, 1]"},
      {[](vsd::Scene& s) { s.light.direction = glm::vec3(0); }, "light direction"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].expected);
    vsd::Scene s = one_triangle();
    cases[i].break_it(s);
    expect_contains(error_of([&] { vsd::validate(s); }), cases[i].expected);
  }
  vsd::Scene s = one_triangle();
  s.meshes[0].positions[0].x = nan;
  expect_contains(error_of([&] { vsd::validate(s); }), "vertex 0 has a non-finite coordinate");
}

}  // namespace
