// The STL and glTF / GLB readers (src/scene/io/stl.cpp, gltf.cpp): face order, node transforms,
// strips and fans, sparse accessors and strides as the specification says; and every hostile
// file of issue 8 (deep node chains, shared children, lying GLB chunk lengths, buffers outside
// the folder, devices, FIFOs, other formats under these extensions) refused with one line, fast.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "test_util.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace {

using Json = nlohmann::json;
using vsd::test::error_of;
using vsd::test::expect_contains;

std::string base64(std::string_view bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (n > 1) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (n > 2) v |= uint8_t(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += n > 1 ? kDigits[(v >> 6) & 63] : '=';
    out += n > 2 ? kDigits[v & 63] : '=';
  }
  return out;
}

template <class T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// A glTF document under construction: one buffer, views and accessors appended to it.
struct GltfBuilder {
  Json doc = {{"asset", {{"version", "2.0"}}}};
  std::string bin;

  // A buffer view of `data` (4-byte aligned in the buffer); its index.
  size_t view(std::string_view data, size_t stride = 0) {
    while (bin.size() % 4) bin.push_back('\0');
    Json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size()}};
    if (stride) v["byteStride"] = stride;
    bin += data;
    doc["bufferViews"].push_back(v);
    return doc["bufferViews"].size() - 1;
  }
  size_t accessor(Json a) {
    doc["accessors"].push_back(std::move(a));
    return doc["accessors"].size() - 1;
  }
  size_t positions(const std::vector<float>& xyz) {
    return accessor({{"bufferView", view(bytes_of(xyz))},
                     {"componentType", 5126},
                     {"count", xyz.size() / 3},
                     {"type", "VEC3"}});
  }
  template <class T>
  size_t indices(const std::vector<T>& i) {
    const int code = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
    return accessor({{"bufferView", view(bytes_of(i))},
                     {"componentType", code},
                     {"count", i.size()},
                     {"type", "SCALAR"}});
  }
  // A mesh of one primitive; its index.
  size_t mesh(size_t position, int indices = -1, int mode = -1, int material = -1) {
    Json p = {{"attributes", {{"POSITION", position}}}};
    if (indices >= 0) p["indices"] = indices;
    if (mode >= 0) p["mode"] = mode;
    if (material >= 0) p["material"] = material;
    doc["meshes"].push_back({{"primitives", {p}}});
    return doc["meshes"].size() - 1;
  }
  size_t node(Json n) {
    doc["nodes"].push_back(std::move(n));
    return doc["nodes"].size() - 1;
  }
  // The document with one buffer, its byteLength `extra` bytes more than it has.
  Json with_buffer(Json buffer, size_t extra = 0) const {
    Json d = doc;
    buffer["byteLength"] = bin.size() + extra;
    d["buffers"] = {buffer};
    return d;
  }
  std::string gltf() const {
    return with_buffer({{"uri", "data:application/octet-stream;base64," + base64(bin)}}).dump();
  }
  std::string glb(size_t extra = 0) const {
    std::string json = with_buffer(Json::object(), extra).dump();
    while (json.size() % 4) json.push_back(' ');
    std::string b = bin;
    while (b.size() % 4) b.push_back('\0');
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    const size_t total = 12 + 8 + json.size() + 8 + b.size();
    return "glTF" + u32(2) + u32(uint32_t(total)) + u32(uint32_t(json.size())) + u32(0x4E4F534A) +
           json + u32(uint32_t(b.size())) + u32(0x004E4942) + b;
  }
};

std::vector<uint32_t> face(const vsd::Mesh& m, size_t f) {
  return {m.indices.begin() + m.face_offsets[f], m.indices.begin() + m.face_offsets[f + 1]};
}
std::vector<glm::vec3> corners(const vsd::Mesh& m, size_t f) {
  std::vector<glm::vec3> c;
  for (uint32_t i : face(m, f)) c.push_back(m.positions[i]);
  return c;
}

class GltfStlTest : public vsd::test::ScratchDirTest {
 protected:
  vsd::Mesh load(const std::string& path) {
    materials_ = {vsd::Material{}};
    return vsd::load_mesh(path, materials_);
  }
  std::string error(const std::string& path) {
    return error_of([&] { load(path); });
  }
  std::vector<vsd::Material> materials_;
};

// One triangle (0,0,0) (1,0,0) (0,1,0) as a builder.
GltfBuilder triangle() {
  GltfBuilder g;
  const size_t pos = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  g.mesh(pos);
  g.node({{"mesh", 0}});
  return g;
}

// Node A (translate x 10, quad "red") with child C (translate y 5, the same quad), then node B
// (mirror in x, the quad with an unnamed green material). Each quad is two triangles.
constexpr const char* kNodesGltf =
    R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],)"
    R"("nodes":[{"name":"A","mesh":0,"translation":[10,0,0],"children":[2]},)"
    R"({"name":"B","mesh":1,"scale":[-1,1,1]},{"name":"C","mesh":0,"translation":[0,5,0]}],)"
    R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]},)"
    R"({"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":1}]}],)"
    R"("materials":[{"name":"red","pbrMetallicRoughness":{"baseColorFactor":[1,0,0,0.5]},)"
    R"("alphaMode":"BLEND"},{"pbrMetallicRoughness":{"baseColorFactor":[0,1,0,1]}}],)"
    R"("buffers":[{"byteLength":60,"uri":"data:application/octet-stream;base64,)"
    R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAACAPwAAgD8AAAAAAAAAAAAAgD8AAAAAAAABAAIAAAACAAMA"}],)"
    R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},)"
    R"({"buffer":0,"byteOffset":48,"byteLength":12}],)"
    R"("accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3",)"
    R"("min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}]})";

// Most of what the reader implements in one file: indexed triangles (8-, 16- and 32-bit
// indices), a strip and a fan, interleaved positions (byteStride), a sparse accessor, TRS and
// matrix nodes, a mirroring node, a mesh used by two nodes, materials with and without names and
// a primitive without one.
GltfBuilder features() {
  GltfBuilder g;
  // A pentagon's corners: 0 at the centre, then round.
  const size_t pent = g.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1.5f, 0, -1, 1, 0});
  g.doc["materials"] = {{{"name", "quarter"},
                         {"alphaMode", "BLEND"},
                         {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 0.25}}}}},
                        {{"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 1, 1}}}}}};
  g.mesh(pent, int(g.indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3})), -1, 0);  // mesh 0
  g.mesh(pent, -1, 5);                                                          // 1: strip
  g.mesh(pent, int(g.indices(std::vector<uint32_t>{0, 1, 2, 3, 4})), 6, 1);     // 2: fan
  // 3: positions interleaved with normals (stride 24), 16-bit indices.
  std::vector<float> interleaved;
  for (int i = 0; i < 4; ++i) {
    for (float v : {float(i), float(i * i), 2.0f, 0.0f, 0.0f, 1.0f}) interleaved.push_back(v);
  }
  const size_t view = g.view(bytes_of(interleaved), 24);
  const size_t inter =
      g.accessor({{"bufferView", view}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  g.mesh(inter, int(g.indices(std::vector<uint16_t>{0, 1, 2, 2, 1, 3})), 4, 0);
  // 4: the pentagon with corners 1 and 3 moved by a sparse substitution.
  const size_t sparse_idx = g.view(bytes_of(std::vector<uint16_t>{1, 3}));
  const size_t sparse_val = g.view(bytes_of(std::vector<float>{5, 0, 0, 0, 5, 0}));
  const size_t moved =
      g.accessor({{"bufferView", g.doc["accessors"][pent]["bufferView"]},
                  {"componentType", 5126},
                  {"count", 5},
                  {"type", "VEC3"},
                  {"sparse",
                   {{"count", 2},
                    {"indices", {{"bufferView", sparse_idx}, {"componentType", 5123}}},
                    {"values", {{"bufferView", sparse_val}}}}}});
  g.mesh(moved, int(g.indices(std::vector<uint8_t>{0, 1, 2, 0, 3, 4})));
  // Root 0 (turned 90 degrees about z, moved) with children: mesh 0, the strip mirrored by a
  // matrix, mesh 0 again; root 4 scales the fan; roots 5 and 6 hold meshes 3 and 4.
  const double h = std::sqrt(0.5);
  g.node({{"rotation", {0, 0, h, h}}, {"translation", {1, 2, 3}}, {"children", {1, 2, 3}}});
  g.node({{"mesh", 0}});
  g.node({{"mesh", 1}, {"matrix", {1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}});
  g.node({{"mesh", 0}, {"translation", {0, 0, 1}}});
  g.node({{"mesh", 2}, {"scale", {2, 2, 2}}});
  g.node({{"mesh", 3}});
  g.node({{"mesh", 4}});
  g.doc["scenes"] = {{{"nodes", {0, 4, 5, 6}}}};
  g.doc["scene"] = 0;
  return g;
}

constexpr const char* kAsciiStl =
    "solid two\n"
    "  facet normal 0 0 1\n    outer loop\n"
    "      vertex 0 0 0\n      vertex 1 0 0\n      vertex 1 1 0\n"
    "    endloop\n  endfacet\n"
    "  facet normal 0 0 1\n    outer loop\n"
    "      vertex 0 0 0\n      vertex 1 1 0\n      vertex 0 1 0.5\n"
    "    endloop\n  endfacet\n"
    "endsolid two\n";

// The same two triangles as a binary STL (with `count` in the header, and `extra` bytes after).
std::string binary_stl(uint32_t count = 2, size_t extra = 0) {
  std::string s(80, ' ');
  s.replace(0, 5, "solid");  // as some exporters write it: the size decides
  s.append(reinterpret_cast<const char*>(&count), 4);
  const std::vector<std::vector<float>> tris = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0},
                                                {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0.5f}};
  for (const auto& t : tris) {
    s += bytes_of(t);
    s += std::string(2, '\0');
  }
  return s + std::string(extra, '\0');
}

}  // namespace

// --- STL -----------------------------------------------------------------------------------------

// Each triangle keeps its own three vertices, in file order, ASCII and binary alike (as assimp
// read them).
TEST_F(GltfStlTest, StlAsciiAndBinaryKeepTrianglesInOrder) {
  for (const std::string& path : {write("a.stl", kAsciiStl), write("b.stl", binary_stl())}) {
    SCOPED_TRACE(path);
    const vsd::Mesh m = load(path);
    ASSERT_EQ(m.face_count(), 2u);
    EXPECT_EQ(m.positions,
              (std::vector<glm::vec3>{
                  {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}}));
    EXPECT_EQ(face(m, 1), (std::vector<uint32_t>{3, 4, 5}));
    EXPECT_EQ(m.face_material, (std::vector<uint32_t>{0, 0}));
    EXPECT_EQ(materials_.size(), 1u);  // STL has no materials
  }
  // Keywords in capitals and several solids in one file.
  std::string upper = kAsciiStl;
  for (const char* k : {"facet", "outer", "vertex"}) {
    for (size_t at = upper.find(k); at != std::string::npos; at = upper.find(k, at + 1)) {
      for (size_t i = 0; i < std::strlen(k); ++i) upper[at + i] = char(std::toupper(upper[at + i]));
    }
  }
  EXPECT_EQ(load(write("two.stl", upper + kAsciiStl)).face_count(), 4u);
}

// assimp kept 3 of 4 vertices, accepted a truncated file and a binary STL of the wrong size.
TEST_F(GltfStlTest, StlErrorsNameTheLine) {
  const std::string head = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "vertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n",
       ":7: facet 0 has more than 3 vertices (STL facets are triangles)"},
      {head + "vertex 1 0 0\n",
       ":5: unexpected end of file in facet 0 (after 2 of its 3 vertices)"},
      {std::string(kAsciiStl).substr(0, std::string(kAsciiStl).size() - 13),
       ":15: unexpected end of file in a solid (expected 'endsolid')"},
      {head + "vertex 1 0\n", ":5: facet 0 vertex 1 has fewer than 3 numbers"},
      {head + "vertex 1 0 0 0\n", ":5: facet 0 vertex 1 has more than 3 numbers: '0'"},
      {head + "vertex 1 nan 0\n", ":5: facet 0 vertex 1 has a non-finite coordinate ('nan')"},
      {head + "vertex 1 x 0\n", ":5: facet 0 vertex 1: 'x' is not a number"},
      {"solid x\nfacet 0 0 1\n", ":2: facet 0: expected 'facet normal x y z', got 'facet 0 0 1'"},
      {"solid x\nfacet normal 0 0 1\nvertex 0 0 0\n",
       ":3: expected 'outer' in facet 0, got 'vertex 0 0 0'"},
      {"solid x\nbanana\n", ":2: expected 'facet' or 'endsolid', got 'banana'"},
      {std::string(kAsciiStl) + "junk\n",
       ":17: expected 'solid' or the end of the file, got 'junk'"},
      {"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
       "endloop x\n",
       ":7: unexpected 'x' after 'endloop'"},
      {binary_stl(3),
       ": binary (it has NUL bytes) but its size is wrong: a binary STL of 3 "
       "triangles (the count at byte 80) has 84 + 50 * 3 = 234 bytes, not 184"},
      {binary_stl(2, 1),
       ": binary (it has NUL bytes) but its size is wrong: a binary STL of 2 triangles (the count "
       "at byte 80) has 84 + 50 * 2 = "
       "184 bytes, not 185"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       ": not an STL file (it starts with 'OFF'): an ASCII STL starts with 'solid', and a binary "
       "STL has at least 84 bytes"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].first);
    const std::string path = write("bad" + std::to_string(i) + ".stl", cases[i].first);
    expect_contains(error(path), path + cases[i].second);
  }
  // A binary STL's non-finite coordinate names the triangle and its byte.
  std::string nan = binary_stl();
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + 84 + 50 + 12 + 4, &q, 4);
  const std::string path = write("nan.stl", nan);
  EXPECT_EQ(error(path), path + ": triangle 1 has a non-finite coordinate (nan) (at byte 134)");
}

// --- glTF: what a valid file gives ---------------------------------------------------------------

TEST_F(GltfStlTest, GltfBakesNodeTransformsInSceneGraphOrder) {
  const vsd::Mesh m = load(write("nodes.gltf", kNodesGltf));
  const std::vector<vsd::Material>& materials = materials_;
  ASSERT_EQ(m.face_count(), 6u);  // A, then its child C, then B
  auto corner = [&](size_t f, size_t k) { return m.positions[face(m, f)[k]]; };
  EXPECT_EQ(corner(0, 0), glm::vec3(10, 0, 0));
  EXPECT_EQ(corner(0, 1), glm::vec3(11, 0, 0));
  EXPECT_EQ(corner(2, 0), glm::vec3(10, 5, 0));
  EXPECT_EQ(corner(4, 0), glm::vec3(0, 0, 0));
  for (size_t f = 0; f < m.face_count(); ++f) {
    // Every face still faces +z: the mirrored node's corners were reversed.
    const glm::vec3 n = glm::cross(corner(f, 1) - corner(f, 0), corner(f, 2) - corner(f, 0));
    EXPECT_GT(n.z, 0.0f) << "face " << f;
  }
  ASSERT_EQ(materials.size(), 3u);
  EXPECT_EQ(materials[1].name, "red");
  EXPECT_EQ(materials[1].base_color, glm::vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(materials[1].opacity, 0.5f);
  EXPECT_EQ(materials[2].name, "material 1");
  EXPECT_EQ(materials[2].base_color, glm::vec3(0, 1, 0));
  EXPECT_EQ(m.face_material, (std::vector<uint32_t>{1, 1, 1, 1, 2, 2}));
}

// The same file, as assimp read it: node order (A, its child C, then B), transforms
// baked in, the mirrored node's corners reversed, materials by first use.
TEST_F(GltfStlTest, GltfNodesAsAssimpReadThem) {
  const vsd::Mesh m = load(write("nodes.gltf", kNodesGltf));
  EXPECT_EQ(m.positions, (std::vector<glm::vec3>{{10, 0, 0},
                                                 {11, 0, 0},
                                                 {11, 1, 0},
                                                 {10, 1, 0},
                                                 {10, 5, 0},
                                                 {11, 5, 0},
                                                 {11, 6, 0},
                                                 {10, 6, 0},
                                                 {0, 0, 0},
                                                 {-1, 0, 0},
                                                 {-1, 1, 0},
                                                 {0, 1, 0}}));
  EXPECT_EQ(m.indices,
            (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 10, 9, 8, 11, 10}));
  EXPECT_EQ(m.face_material, (std::vector<uint32_t>{1, 1, 1, 1, 2, 2}));
  ASSERT_EQ(materials_.size(), 3u);
  EXPECT_EQ(materials_[1].name, "red");
  EXPECT_FLOAT_EQ(materials_[1].opacity, 0.5f);
  EXPECT_EQ(materials_[2].name, "material 1");
  EXPECT_EQ(materials_[2].base_color, glm::vec3(0, 1, 0));
}

// features() as .gltf and as .glb gives what assimp 5.2.5 gave (positions to float rounding:
// assimp composes node transforms in float, we in double), except in two places where we follow
// the specification: a strip's odd triangles start at corner i (assimp: i + 1; the same triangle,
// the same winding), and the primitive without a material gets one called "glTF default"
// (assimp: "material 2", though the file has no materials[2]).
TEST_F(GltfStlTest, GltfFeaturesAsAssimpReadThem) {
  const std::vector<glm::vec3> positions = {
      {1, 2, 3}, {1, 3, 3}, {0, 3, 3}, {-0.5f, 2, 3}, {0, 1, 3},    // node 1: mesh 0, turned, moved
      {1, 2, 3}, {1, 3, 3}, {2, 3, 3}, {2.5f, 2, 3},  {2, 1, 3},    // node 2: the strip, mirrored
      {1, 2, 4}, {1, 3, 4}, {0, 3, 4}, {-0.5f, 2, 4}, {0, 1, 4},    // node 3: mesh 0 again
      {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 3, 0},     {-2, 2, 0},   // node 4: the fan, scaled
      {0, 0, 2}, {1, 1, 2}, {2, 4, 2}, {3, 9, 2},                   // node 5: strided positions
      {0, 0, 0}, {5, 0, 0}, {1, 1, 0}, {0, 5, 0},     {-1, 1, 0}};  // node 6: sparse
  const std::vector<uint32_t> indices = {0,  1,  2,  0,  2,  3,  5,  7,  6,  6,  7,  8,  7,  9,
                                         8,  10, 11, 12, 10, 12, 13, 15, 16, 17, 15, 17, 18, 15,
                                         18, 19, 20, 21, 22, 22, 21, 23, 24, 25, 26, 24, 27, 28};
  const GltfBuilder g = features();
  for (const std::string& path : {write("f.gltf", g.gltf()), write("f.glb", g.glb())}) {
    SCOPED_TRACE(path);
    const vsd::Mesh m = load(path);
    ASSERT_EQ(m.positions.size(), positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
      EXPECT_LT(glm::length(m.positions[i] - positions[i]), 1e-6f) << "position " << i;
    }
    EXPECT_EQ(m.indices, indices);
    EXPECT_EQ(m.face_material, (std::vector<uint32_t>{1, 1, 2, 2, 2, 1, 1, 3, 3, 3, 1, 1, 2, 2}));
    ASSERT_EQ(materials_.size(), 4u);
    EXPECT_EQ(materials_[1].name, "quarter");
    EXPECT_EQ(materials_[1].base_color, glm::vec3(0.5f, 0.25f, 1));
    EXPECT_EQ(materials_[1].opacity, 0.25f);
    EXPECT_EQ(materials_[2].name, "glTF default");
    EXPECT_EQ(materials_[2].base_color, glm::vec3(1));
    EXPECT_EQ(materials_[3].name, "material 1");
    EXPECT_EQ(materials_[3].base_color, glm::vec3(0, 0, 1));
  }
}

// Without a "scene", the first scene; without scenes, every root node in index order. OPAQUE
// ignores alpha, MASK makes it all or nothing.
TEST_F(GltfStlTest, GltfDefaultSceneAndAlphaModes) {
  GltfBuilder g = triangle();
  g.node({{"mesh", 0}, {"translation", {5, 0, 0}}});
  g.node({{"mesh", 0}, {"translation", {9, 0, 0}}});
  EXPECT_EQ(load(write("all.gltf", g.gltf())).face_count(), 3u);
  g.doc["scenes"] = {{{"nodes", {2, 1}}}, {{"nodes", {0}}}};
  const vsd::Mesh m = load(write("first.gltf", g.gltf()));
  ASSERT_EQ(m.face_count(), 2u);
  EXPECT_EQ(m.positions[0], glm::vec3(9, 0, 0));
  g.doc["scene"] = 1;
  EXPECT_EQ(load(write("second.gltf", g.gltf())).face_count(), 1u);

  for (const auto& [mode, alpha, opacity] : {std::tuple{"OPAQUE", 0.3, 1.0f},
                                             {"MASK", 0.3, 0.0f},
                                             {"MASK", 0.6, 1.0f},
                                             {"BLEND", 0.3, 0.3f}}) {
    GltfBuilder t = triangle();
    t.doc["meshes"][0]["primitives"][0]["material"] = 0;
    t.doc["materials"] = {
        {{"alphaMode", mode}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, alpha}}}}}};
    load(write("alpha.gltf", t.gltf()));
    EXPECT_FLOAT_EQ(materials_[1].opacity, opacity) << mode << " " << alpha;
  }
}

// Positions as normalized shorts under KHR_mesh_quantization, a node chain at the depth limit,
// a buffer in a file with %-escapes in its name.
TEST_F(GltfStlTest, GltfQuantizedPositionsChainsAndBufferFiles) {
  GltfBuilder g;
  const size_t q = g.accessor({{"bufferView", g.view(bytes_of(std::vector<int16_t>{
                                                  0, 0, 0, 0, 32767, 0, 0, 0, 0, -32767, 0, 0}))},
                               {"componentType", 5122},
                               {"normalized", true},
                               {"count", 3},
                               {"type", "VEC3"},
                               {"byteOffset", 0}});
  // VEC3 of shorts is 6 bytes, padded to 8 per element (stride 8) as the extension asks.
  g.doc["bufferViews"][0]["byteStride"] = 8;
  g.doc["bufferViews"][0]["byteLength"] = 24;
  g.mesh(q);
  g.node({{"mesh", 0}});
  const std::string plain = write("q.gltf", g.gltf());
  expect_contains(error(plain), "accessors[0] is VEC3 signed short; positions must be VEC3 float");
  g.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
  g.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  const vsd::Mesh m = load(write("q2.gltf", g.gltf()));
  EXPECT_EQ(m.positions, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, -1, 0}}));

  // 1000 nested nodes (the limit), each moving by 1 in x: the triangle ends at x = 1000.
  GltfBuilder chain = triangle();
  chain.doc["nodes"] = Json::array();
  for (int i = 0; i < 999; ++i) chain.node({{"children", {i + 1}}, {"translation", {1, 0, 0}}});
  chain.node({{"mesh", 0}, {"translation", {1, 0, 0}}});
  EXPECT_EQ(load(write("chain.gltf", chain.gltf())).positions[0], glm::vec3(1000, 0, 0));

  GltfBuilder file = triangle();
  write("sub/my buffer.bin", file.bin);
  const std::string path =
      write("sub/f.gltf", file.with_buffer({{"uri", "my%20buffer.bin"}}).dump());
  EXPECT_EQ(load(path).positions[1], glm::vec3(1, 0, 0));
}

// A GLB of about a million triangles (a 708 x 708 grid of quads, each two triangles, 32-bit
// indices) gives the same positions and faces as the same mesh written as OFF.
TEST_F(GltfStlTest, GlbOfAMillionTrianglesEqualsTheSameMeshAsOff) {
  constexpr uint32_t kN = 708;
  std::vector<float> xyz;
  std::vector<uint32_t> idx;
  std::string off =
      "OFF\n" + std::to_string((kN + 1) * (kN + 1)) + " " + std::to_string(2 * kN * kN) + " 0\n";
  char line[96];
  for (uint32_t y = 0; y <= kN; ++y) {
    for (uint32_t x = 0; x <= kN; ++x) {
      const float p[3] = {float(x) * 0.37f, float(y) * 1.13f, std::sin(float(x * y) * 1e-3f)};
      xyz.insert(xyz.end(), p, p + 3);
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p[0], p[1], p[2]);
      off += line;
    }
  }
  for (uint32_t y = 0; y < kN; ++y) {
    for (uint32_t x = 0; x < kN; ++x) {
      const uint32_t a = y * (kN + 1) + x, b = a + 1, c = a + kN + 2, d = a + kN + 1;
      for (uint32_t i : {a, b, c, a, c, d}) idx.push_back(i);
      std::snprintf(line, sizeof line, "3 %u %u %u\n3 %u %u %u\n", a, b, c, a, c, d);
      off += line;
    }
  }
  GltfBuilder g;
  g.mesh(g.positions(xyz), int(g.indices(idx)));
  g.node({{"mesh", 0}});
  const auto start = std::chrono::steady_clock::now();
  const vsd::Mesh from_glb = load(write("grid.glb", g.glb()));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const vsd::Mesh from_off = load(write("grid.off", off));
  EXPECT_EQ(from_glb.face_count(), 2u * kN * kN);
  EXPECT_EQ(from_glb.positions, from_off.positions);
  EXPECT_EQ(from_glb.indices, from_off.indices);
  EXPECT_EQ(from_glb.face_offsets, from_off.face_offsets);
  EXPECT_LT(seconds, 10.0);
}

// --- glTF: hostile files (issue 8) ---------------------------------------------------------------

// 100,000 nested nodes: assimp recursed until SIGSEGV. Refused at the depth limit, at once.
TEST_F(GltfStlTest, GltfDeepChainIsRefusedNotACrash) {
  GltfBuilder g = triangle();
  g.doc["nodes"] = Json::array();
  for (int i = 0; i < 99'999; ++i) g.node({{"children", {i + 1}}});
  g.node({{"mesh", 0}});
  const std::string path = write("deep.gltf", g.gltf());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(error(path), path + ": nodes[1000]: is nested 1001 deep, over the limit of 1000");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// Each of 30 nodes lists the next one twice: 2^30 paths, which assimp walked (gigabytes, minutes).
// A glTF node has one parent at most; every way of giving it two is refused.
TEST_F(GltfStlTest, GltfSharedChildrenAndCyclesAreRefused) {
  GltfBuilder g = triangle();
  g.doc["nodes"] = Json::array();
  for (int i = 0; i < 30; ++i) g.node({{"children", {i + 1, i + 1}}});
  g.node({{"mesh", 0}});
  std::string path = write("dag.gltf", g.gltf());
  EXPECT_EQ(error(path), path + ": nodes[0].children[1]: lists nodes[1] a second time");

  const std::vector<std::pair<Json, std::string>> cases = {
      {Json::array({{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}}),
       "nodes[1].children[0]: nodes[2] is already a child of nodes[0] (a glTF node has at most "
       "one parent)"},
      {Json::array({{{"children", {1}}}, {{"children", {0}}, {"mesh", 0}}}),
       "nodes[0]: is in (or under) a cycle of children (glTF nodes form trees)"},
      {Json::array({{{"children", {0}}, {"mesh", 0}}}),
       "nodes[0]: is in (or under) a cycle of children (glTF nodes form trees)"},
      {Json::array({{{"children", {7}}}}),
       "nodes[0].children[0]: nodes[7] does not exist (there are 1)"},
  };
  for (const auto& [nodes, expected] : cases) {
    GltfBuilder c = triangle();
    c.doc["nodes"] = nodes;
    path = write("bad.gltf", c.gltf());
    EXPECT_EQ(error(path), path + ": " + expected);
  }
  GltfBuilder c = triangle();
  c.node({{"children", {0}}});
  c.doc["scenes"] = {{{"nodes", {1, 0}}}};
  path = write("notroot.gltf", c.gltf());
  EXPECT_EQ(error(path), path +
                             ": scenes[0].nodes[1]: nodes[0] is not a root node (it is a child "
                             "of nodes[1])");
}

// A mesh copied by many nodes: the copies are counted before they are made. (The node lists are
// written as text: building a million nodes with nlohmann takes seconds.)
TEST_F(GltfStlTest, GltfCopiesAreCountedBeforeTheyAreMade) {
  auto with_nodes = [](const GltfBuilder& g, size_t n) {
    std::string nodes = "[";
    for (size_t i = 0; i < n; ++i) nodes += i ? R"(,{"mesh":0})" : R"({"mesh":0})";
    std::string text = g.with_buffer({{"uri", "data:;base64," + base64(g.bin)}}).dump();
    const size_t at = text.find(R"("nodes":[])");
    return text.replace(at, 10, R"("nodes":)" + nodes + "]");
  };
  GltfBuilder g = triangle();
  g.doc["nodes"] = Json::array();
  std::string path = write("many.gltf", with_nodes(g, 1'000'001));
  EXPECT_EQ(error(path), path + ": nodes: 1000001 nodes are over the limit of 1000000");
  // 60 positions and 60 corners per copy: the 279,621st copy passes 2^25.
  GltfBuilder big;
  big.mesh(big.positions(std::vector<float>(3 * 60, 0.0f)));
  big.doc["nodes"] = Json::array();
  path = write("copies.gltf", with_nodes(big, 300'000));
  EXPECT_EQ(error(path), path +
                             ": nodes[279620]: the nodes so far place 33554520 positions and "
                             "corners, over the limit of 33554432 (the larger of 2^25 and the "
                             "bytes read; each node makes its own copy of its mesh)");
}

// A GLB whose JSON chunk says 4 GiB (assimp allocated it), and the other lies a header can tell.
TEST_F(GltfStlTest, GlbHeaderAndChunksAreCheckedAgainstTheFile) {
  const std::string good = triangle().glb();
  auto with_u32 = [&](size_t at, uint32_t v) {
    std::string s = good;
    std::memcpy(s.data() + at, &v, 4);
    return s;
  };
  const uint32_t json_length = [&] {
    uint32_t v;
    std::memcpy(&v, good.data() + 12, 4);
    return v;
  }();
  const size_t rest = good.size() - 20;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with_u32(12, 0xFFFFFFFF),
       "chunk 0 (at byte 12): says 4294967295 bytes, only " + std::to_string(rest) + " follow"},
      {with_u32(4, 1), "GLB version 1 is not supported (only 2: glTF 2.0)"},
      {with_u32(8, uint32_t(good.size() + 1)),
       "the GLB header says " + std::to_string(good.size() + 1) + " bytes, the file has " +
           std::to_string(good.size())},
      {with_u32(16, 0x004E4942), "chunk 0 (at byte 12): the first chunk must be JSON"},
      {with_u32(20 + json_length + 4, 0x4E4F534A),
       "chunk 1 (at byte " + std::to_string(20 + json_length) + "): a second JSON chunk"},
      {good.substr(0, 10), "truncated GLB header (10 of 12 bytes)"},
      {"<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"></COLLADA>\n",
       "not a GLB file (it starts with '<?xml version=\"1.0\"?>')"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "not a GLB file (it starts with 'OFF')"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].second);
    const std::string path = write("bad" + std::to_string(i) + ".glb", cases[i].first);
    EXPECT_EQ(error(path), path + ": " + cases[i].second);
  }
  // A BIN chunk with fewer bytes than the buffer's byteLength; a GLB without a BIN chunk.
  std::string path = write("short.glb", triangle().glb(4));
  EXPECT_EQ(error(path), path + ": buffers[0]: byteLength is 40 but it has only 36 bytes");
  std::string no_bin = triangle().glb();
  no_bin.resize(20 + json_length);
  const uint32_t size = uint32_t(no_bin.size());
  std::memcpy(no_bin.data() + 8, &size, 4);
  path = write("nobin.glb", no_bin);
  EXPECT_EQ(error(path), path + ": buffers[0]: has no uri, and the GLB has no BIN chunk");
}

// Other formats named .gltf: assimp read whatever its sniffing found.
TEST_F(GltfStlTest, TheExtensionDecidesTheFormat) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"x.gltf", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"x.stl", "ply\nformat ascii 1.0\nelement vertex 3\n"},
      {"y.gltf", triangle().glb()},
      {"z.gltf", "<?xml version=\"1.0\"?>\n<COLLADA/>\n"},
  };
  const std::vector<std::string> expected = {
      ": not a glTF file (it starts with 'OFF')",
      ": not an STL file (it starts with 'ply'): an ASCII STL starts with 'solid'",
      ": is a binary glTF (GLB), not a glTF JSON file (name it .glb)",
      ": not a glTF file (it starts with '<?xml version=\"1.0\"?>')",
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = write(cases[i].first, cases[i].second);
    expect_contains(error(path), path + expected[i]);
  }
}

// Buffer URIs: only inside the scene's folder, only regular files, only data: and file names.
TEST_F(GltfStlTest, GltfBufferUrisGoThroughTheFileAccessRules) {
  const GltfBuilder g = triangle();
  write("x.bin", g.bin);
  auto gltf_with = [&](const std::string& name, const std::string& uri) {
    return write(name, g.with_buffer({{"uri", uri}}).dump());
  };
  std::string path = gltf_with("scene/up.gltf", "../x.bin");
  EXPECT_EQ(error(path), path + ": buffers[0].uri: '../x.bin' is outside the scene's folder " +
                             (dir_ / "scene").string() +
                             " (allow other folders with --allow-path DIR)");
  path = gltf_with("scene/zero.gltf", "/dev/zero");
  expect_contains(error(path), path + ": buffers[0].uri: '/dev/zero' is outside");
  // Allowed everywhere, a device is still no file; nor a FIFO, which must not block.
  vsd::LoadOptions everywhere;
  everywhere.allowed_folders = {"/"};
  EXPECT_EQ(error_of([&] { vsd::load_mesh(path, materials_, everywhere); }),
            "/dev/zero: cannot read: a character device, not a file");
  const std::string fifo = (dir_ / "scene" / "fifo.bin").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  path = gltf_with("scene/fifo.gltf", "fifo.bin");
  EXPECT_EQ(error(path), fifo + ": cannot read: a FIFO, not a file");

  const std::vector<std::pair<std::string, std::string>> uris = {
      {"http://example.com/x.bin",
       "buffers[0].uri 'http://example.com/x.bin': uses the scheme 'http' (only data: URIs and "
       "relative file names are supported)"},
      {"data:application/octet-stream,abc",
       "is a data: URI without ';base64,' (glTF embeds buffers in base64)"},
      {"data:application/octet-stream;base64,AA*A", "is not valid base64: '*' at character 39"},
      {"data:application/octet-stream;base64,A",
       "is not valid base64 (its length is not possible)"},
      {"x%2", "has a '%' not followed by two hexadecimal digits"},
      {"x%00.bin", "names a file with a NUL byte"},
      {"data:application/octet-stream;base64,AAAA",
       "buffers[0]: byteLength is 36 but it has only 3 bytes"},
  };
  for (const auto& [uri, expected] : uris) {
    path = gltf_with("scene/uri.gltf", uri);
    expect_contains(error(path),
                    path + ": " + (expected.starts_with("buffers") ? "" : "buffers[0].uri "));
    expect_contains(error(path), expected);
  }
}

// What the specification forbids or vsd does not implement, refused with the element named.
TEST_F(GltfStlTest, GltfErrorsNameTheElement) {
  using Edit = std::function<void(GltfBuilder&)>;
  const std::vector<std::pair<Edit, std::string>> cases = {
      {[](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["mode"] = 1; },
       "meshes[0].primitives[0]: mode 1 (lines) is not supported (faces need triangles: modes 4, "
       "5 and 6)"},
      {[](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["mode"] = 0; },
       "meshes[0].primitives[0]: mode 0 (points) is not supported"},
      {[](GltfBuilder& g) { g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
       "extensionsRequired[0]: 'KHR_draco_mesh_compression' is not supported"},
      {[](GltfBuilder& g) { g.doc["asset"]["version"] = "1.0"; },
       "asset.version: '1.0' is not glTF 2.0"},
      {[](GltfBuilder& g) { g.doc.erase("asset"); }, "missing required field 'asset'"},
      {[](GltfBuilder& g) { g.doc["accessors"][0]["count"] = 4; },
       "accessors[0]: 4 elements of 12 bytes every 12 from byte 0 run past the end of its buffer "
       "view (36 bytes)"},
      {[](GltfBuilder& g) { g.doc["accessors"][0]["byteOffset"] = UINT64_MAX; },
       "accessors[0]: 3 elements of 12 bytes every 12 from byte 18446744073709551615 run past"},
      {[](GltfBuilder& g) { g.doc["bufferViews"][0]["byteOffset"] = UINT64_MAX - 10; },
       "bufferViews[0]: bytes 18446744073709551605 + 36 run past the end of buffers[0] (36 bytes)"},
      {[](GltfBuilder& g) { g.doc["accessors"][0]["count"] = 5'000'000'000; },
       "accessors[0].count: 5000000000 elements are more than vsd reads"},
      {[](GltfBuilder& g) { g.doc["bufferViews"][0]["byteStride"] = 8; },
       "accessors[0]: its buffer view's byteStride 8 is smaller than an element (12 bytes)"},
      {[](GltfBuilder& g) { g.doc["accessors"][0]["componentType"] = 5125; },
       "meshes[0].primitives[0].attributes.POSITION: accessors[0] is VEC3 unsigned int; positions "
       "must be VEC3 float"},
      {[](GltfBuilder& g) {
         g.doc["accessors"][0]["count"] = 2;
         g.doc["accessors"][0]["type"] = "VEC2";
       },
       "meshes[0].primitives[0].attributes.POSITION: accessors[0] is VEC2 float; positions must "
       "be VEC3 float"},
      {[](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); },
       "meshes[0].primitives[0]: has no POSITION attribute"},
      {[](GltfBuilder& g) { g.doc["meshes"][0]["primitives"][0]["material"] = 3; },
       "meshes[0].primitives[0].material: materials[3] does not exist (there are 0)"},
      {[](GltfBuilder& g) { g.doc["nodes"][0]["mesh"] = -1; },
       "nodes[0].mesh: must be >= 0 (got -1)"},
      {[](GltfBuilder& g) { g.doc["nodes"][0]["mesh"] = "zero"; },
       "nodes[0].mesh: expected a non-negative integer, got a string"},
      {[](GltfBuilder& g) {
         g.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         g.doc["nodes"][0]["scale"] = {1, 1, 1};
       },
       "nodes[0]: has both a matrix and translation, rotation or scale"},
      {[](GltfBuilder& g) {
         g.doc["nodes"][0]["matrix"] = {1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
       },
       "nodes[0].matrix: its last row must be 0, 0, 0, 1 (node matrices are affine)"},
      {[](GltfBuilder& g) {
         g.doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
       },
       "nodes[0].rotation: is not a unit quaternion (it is zero)"},
      {[](GltfBuilder& g) {
         g.doc["nodes"][0]["translation"] = {0, 0};
       },
       "nodes[0].translation: expected an array of 3 numbers, got 2 values"},
      {[](GltfBuilder& g) {
         g.doc["nodes"][0]["extensions"] = {{"EXT_mesh_gpu_instancing", Json::object()}};
       },
       "nodes[0]: uses EXT_mesh_gpu_instancing, which vsd does not implement"},
      {[](GltfBuilder& g) {
         g.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}};
         g.doc["meshes"][0]["weights"] = {0.5};
       },
       "meshes[0].primitives[0]: has morph targets with non-zero weights"},
      {[](GltfBuilder& g) { g.doc["scene"] = 2; }, "scene: scenes[2] does not exist (there are 0)"},
      {[](GltfBuilder& g) {
         g.doc["materials"] = {{{"alphaMode", "CLEAR"}}};
         g.doc["meshes"][0]["primitives"][0]["material"] = 0;
       },
       "materials[0].alphaMode: 'CLEAR' is not OPAQUE, MASK or BLEND"},
      {[](GltfBuilder& g) {
         g.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorFactor", {2, 0, 0, 1}}}}}};
         g.doc["meshes"][0]["primitives"][0]["material"] = 0;
       },
       "materials[0].pbrMetallicRoughness.baseColorFactor[0]: must be in [0, 1] (got 2.000000)"},
      {[](GltfBuilder& g) { g.doc["accessors"][0]["count"] = 2; },
       "meshes[0].primitives[0]: has 2 vertices (it has no indices), not a multiple of 3 (mode 4, "
       "triangles)"},
      {[](GltfBuilder& g) {
         g.doc["meshes"][0]["primitives"][0]["mode"] = 5;
         g.doc["accessors"][0]["count"] = 2;
       },
       "meshes[0].primitives[0]: has 2 vertices (it has no indices) (a triangle needs 3)"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].second);
    GltfBuilder g = triangle();
    cases[i].first(g);
    const std::string path = write("bad" + std::to_string(i) + ".gltf", g.gltf());
    expect_contains(error(path), path + ": " + cases[i].second);
  }
  // JSON the glTF parser refuses: a duplicate key (nlohmann would keep the last), deep nesting.
  std::string path =
      write("dup.gltf", R"({"asset":{"version":"2.0"},"nodes":[{"mesh":0,"mesh":1}]})");
  EXPECT_EQ(error(path), path + ": nodes[0]: duplicate key 'mesh'");
  path = write("nest.gltf", R"({"asset":{"version":"2.0"},"extras":)" + std::string(300, '[') +
                                std::string(300, ']') + "}");
  std::string nested = "extras";
  for (int i = 0; i < 255; ++i) nested += "[0]";  // the element at the 257th level, shortened
  EXPECT_EQ(error(path), path + ": " + nested.substr(0, 40) + "..." +
                             nested.substr(nested.size() - 30) + ": nested deeper than 256 levels");
  path = write("broken.gltf", R"({"asset":{"version":"2.0"},"nodes":[{)");
  expect_contains(error(path), path + ": malformed JSON at line 1, column ");
}

// Every index is checked against its primitive's positions (assimp dropped the face), also
// where a sparse accessor substitutes it.
TEST_F(GltfStlTest, GltfIndexOutOfRangeNamesTheIndex) {
  GltfBuilder g;
  const size_t pos = g.positions(std::vector<float>(36, 0.0f));
  g.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}},
                     {{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
  std::vector<uint32_t> idx(60, 1);
  idx[57] = 70000;
  g.mesh(pos, int(g.indices(idx)));
  g.doc["meshes"][2]["primitives"].push_back(g.doc["meshes"][2]["primitives"][0]);
  g.doc["meshes"][2]["primitives"][0]["indices"] = g.indices(std::vector<uint16_t>{0, 1, 2});
  g.node({{"mesh", 2}});
  std::string path = write("x.gltf", g.gltf());
  EXPECT_EQ(error(path), path +
                             ": meshes[2].primitives[1].indices[57]: index 70000 out of range "
                             "(12 positions)");
  // The sparse way: indices 0 1 2, with index 1 replaced by 12.
  GltfBuilder s = triangle();
  const size_t view_i = s.view(bytes_of(std::vector<uint8_t>{1}));
  const size_t view_v = s.view(bytes_of(std::vector<uint16_t>{12}));
  const size_t base = s.indices(std::vector<uint16_t>{0, 1, 2});
  s.doc["accessors"][base]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", view_i}, {"componentType", 5121}}},
      {"values", {{"bufferView", view_v}}}};
  s.doc["meshes"][0]["primitives"][0]["indices"] = base;
  path = write("sparse.gltf", s.gltf());
  EXPECT_EQ(error(path), path +
                             ": meshes[0].primitives[0].indices[1]: index 12 out of range "
                             "(3 positions)");
  s.doc["accessors"][base]["sparse"]["count"] = 2;
  path = write("sparse2.gltf", s.gltf());
  expect_contains(error(path), path +
                                   ": accessors[1].sparse.indices: 2 elements of 1 bytes from "
                                   "byte 0 run past the end of its buffer view (1 bytes)");
}

// A mirroring node keeps front faces counter-clockwise: the first corner stays first.
TEST_F(GltfStlTest, GltfMirroredNodeReversesCorners) {
  GltfBuilder g = triangle();
  g.doc["nodes"][0]["scale"] = {-1, 1, 1};
  const vsd::Mesh m = load(write("m.gltf", g.gltf()));
  EXPECT_EQ(corners(m, 0), (std::vector<glm::vec3>{{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}}));
}
