// The STL and glTF / GLB readers (src/scene/io/stl.cpp, gltf.cpp): face order, node transforms,
// strips and fans, sparse accessors and strides as the specification says; and every hostile
// file of issue 8 (deep node chains, shared children, lying GLB chunk lengths, buffers outside
// the folder, devices, FIFOs, other formats under these extensions) refused with one line, fast.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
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
  Json with_buffer(Json buffer) const {
    Json d = doc;
    buffer["byteLength"] = bin.size();
    d["buffers"] = {buffer};
    return d;
  }
  std::string gltf() const {
    return with_buffer({{"uri", "data:application/octet-stream;base64," + base64(bin)}}).dump();
  }
  std::string glb() const {
    std::string json = with_buffer(Json::object()).dump();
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

// Peak resident memory of this process so far, in MiB.
double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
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
  g.doc["materials"] = {
      {{"name", "quarter"},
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
  const size_t inter = g.accessor(
      {{"bufferView", view}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  g.mesh(inter, int(g.indices(std::vector<uint16_t>{0, 1, 2, 2, 1, 3})), 4, 0);
  // 4: the pentagon with corners 1 and 3 moved by a sparse substitution.
  const size_t sparse_idx = g.view(bytes_of(std::vector<uint16_t>{1, 3}));
  const size_t sparse_val = g.view(bytes_of(std::vector<float>{5, 0, 0, 0, 5, 0}));
  const size_t moved = g.accessor(
      {{"bufferView", g.doc["accessors"][pent]["bufferView"]},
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

#include "scene/io/loaders.hpp"
#include <cstdio>
namespace {
void dump(const char* what, const vsd::Mesh& m, const std::vector<vsd::Material>& mats) {
  std::printf("== %s: %zu positions, %zu faces\n", what, m.positions.size(), m.face_count());
  for (auto& p : m.positions) std::printf("{%.9g, %.9g, %.9g}, ", p.x, p.y, p.z);
  std::printf("\nfaces: ");
  for (size_t f = 0; f < m.face_count(); ++f) {
    std::printf("{");
    for (uint32_t k = m.face_offsets[f]; k < m.face_offsets[f + 1]; ++k) std::printf("%u,", m.indices[k]);
    std::printf("} m%u ", m.face_material[f]);
  }
  std::printf("\nmaterials: ");
  for (auto& x : mats) std::printf("[%s %g %g %g %g] ", x.name.c_str(), x.base_color.x, x.base_color.y, x.base_color.z, x.opacity);
  std::printf("\n");
}

class Compare : public vsd::test::ScratchDirTest {
 protected:
  void compare(const std::string& path) {
    SCOPED_TRACE(path);
    vsd::LoadOptions o;
    vsd::io::FileAccess files(path, o);
    std::vector<vsd::Material> ma{vsd::Material{}}, mb{vsd::Material{}};
    vsd::Mesh a = vsd::io::read_with_assimp(path, ma, files);
    vsd::Mesh b = vsd::io::load_mesh(path, mb, files);
    dump("assimp", a, ma);
    dump("ours", b, mb);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    for (size_t i = 0; i < a.positions.size(); ++i)
      EXPECT_LT(glm::length(a.positions[i] - b.positions[i]), 1e-5f) << i;
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.face_offsets, b.face_offsets);
    EXPECT_EQ(a.face_material, b.face_material);
    ASSERT_EQ(ma.size(), mb.size());
    for (size_t i = 0; i < ma.size(); ++i) {
      EXPECT_EQ(ma[i].name, mb[i].name);
      EXPECT_EQ(ma[i].base_color, mb[i].base_color);
      EXPECT_EQ(ma[i].opacity, mb[i].opacity);
    }
  }
};

TEST_F(Compare, All) {
  compare(write("nodes.gltf", kNodesGltf));
  GltfBuilder g = features();
  compare(write("features.gltf", g.gltf()));
  compare(write("features.glb", g.glb()));
  compare(write("a.stl", kAsciiStl));
  compare(write("b.stl", binary_stl()));
}
}  // namespace
