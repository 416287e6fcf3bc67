// A strict glTF 2.0 reader: .gltf (JSON; buffers in base64 data: URIs or in files beside it) and
// .glb (the binary container: a JSON chunk, then a BIN chunk). It follows the Khronos glTF 2.0
// specification, version 2.0.1 (https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html):
// §3.5 scenes and nodes, §3.6 buffers, buffer views and accessors (sparse ones too), §3.7 meshes
// (primitive modes), §3.9 materials, §4 the GLB file format; and KHR_mesh_quantization for
// positions stored as integers.
//
// What it makes of a file: the default scene's nodes walked depth first, children in order (with
// an explicit stack: nothing here recurses on file data), each node's mesh's primitives in order,
// concatenated into one Mesh with the node's world transform baked into the positions, so face
// ids follow the file. A mesh used by several nodes is copied once per node. A node whose
// transform mirrors (negative determinant) has its triangles' corner order reversed (the first
// corner stays first), keeping front faces counter-clockwise. Triangle strips and fans become
// triangles. Points and lines are refused, not dropped, as is every index out of range and
// everything the specification forbids that would change the picture (a node with two parents,
// a cycle of nodes, a required extension vsd does not implement). Every offset, stride and count
// is checked against the bytes present before anything is allocated from it, and the copies the
// nodes make are counted before they are made (docs/limits.md). Materials: the base colour
// factor, and its alpha (by alphaMode) as opacity; textures, cameras, skins and animations are
// not read.
#include <algorithm>
#include <cstring>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <optional>

#include "scene/io/json.hpp"
#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"

namespace vsd::io {

namespace {

using Json = nlohmann::json;

// docs/limits.md says why these numbers.
constexpr uint64_t kMaxNodes = 1'000'000;
constexpr uint32_t kMaxNodeDepth = 1'000;
constexpr uint64_t kMinCopyBudget = uint64_t{1} << 25;

// Required extensions vsd reads (quantized positions) or may ignore (they change textures only,
// which vsd does not read).
constexpr std::string_view kKnownExtensions[] = {"KHR_mesh_quantization", "KHR_texture_transform",
                                                 "KHR_texture_basisu", "EXT_texture_webp",
                                                 "EXT_texture_avif"};

// True for no weights or all zero: morph targets then leave the positions as they are.
bool all_zero(const Json* weights) {
  if (!weights || !weights->is_array()) return weights == nullptr;
  return std::all_of(weights->begin(), weights->end(),
                     [](const Json& w) { return w.is_number() && w.get<double>() == 0; });
}

// "a string", "an array" ... for messages.
std::string type_name(const Json& v) {
  const std::string t = v.is_number() ? "number" : v.type_name();
  return (t == "array" || t == "object" ? "an " : "a ") + t;
}

uint32_t read_u32(std::string_view bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, sizeof v);  // GLB is little-endian, as we are
  return v;
}

// True if [offset, offset + length) lies inside [0, size), without overflow.
bool fits(uint64_t offset, uint64_t length, uint64_t size) {
  return offset <= size && length <= size - offset;
}

// glTF componentType codes (§3.6.2.2).
struct ComponentType {
  uint32_t code;
  const char* name;
  size_t size;
};
constexpr ComponentType kComponentTypes[] = {{5120, "signed byte", 1},  {5121, "unsigned byte", 1},
                                             {5122, "signed short", 2}, {5123, "unsigned short", 2},
                                             {5125, "unsigned int", 4}, {5126, "float", 4}};

// One component at `p` as a double; normalized integers map to [-1, 1] or [0, 1] (§3.11).
double component(uint32_t code, const unsigned char* p, bool normalized) {
  switch (code) {
    case 5120: {
      const double v = static_cast<int8_t>(p[0]);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case 5121:
      return normalized ? p[0] / 255.0 : p[0];
    case 5122: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case 5123: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case 5125: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

int base64_digit(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// An accessor's fields, checked against its buffer view's bytes (but not yet read).
struct Accessor {
  std::string where;  // "accessors[3]"
  std::string kind;   // "VEC3 float"
  const ComponentType* type = nullptr;
  size_t components = 0;  // 1 (SCALAR) or 3 (VEC3): the only kinds vsd reads
  bool normalized = false;
  uint64_t count = 0;
  std::string_view data;  // from the first element; empty without a buffer view (zeros)
  uint64_t stride = 0;
  // Sparse substitution (§3.6.2.3): sorted element indices and their tightly packed values.
  uint64_t sparse_count = 0;
  const ComponentType* sparse_index_type = nullptr;
  std::string_view sparse_indices, sparse_values;

  size_t element_size() const { return components * type->size; }
};

class GltfReader {
 public:
  // `bin`: a GLB's BIN chunk, if it has one; `glb`: whether the file is a GLB.
  GltfReader(const std::string& path, const FileAccess& files, bool glb,
             std::optional<std::string_view> bin, uint64_t input_bytes)
      : path_(path), files_(files), glb_(glb), bin_(bin), input_bytes_(input_bytes) {}

  Mesh read(const Json& root, std::vector<Material>& materials);

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    throw Error(path_ + ": " + (where.empty() ? "" : where + ": ") + reason);
  }

  // --- typed access to the JSON, each naming the element on error ---------------------------
  const Json* member(const Json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  const Json& object_at(const Json& v, const std::string& where) const {
    if (!v.is_object()) fail(where, "expected an object, got " + type_name(v));
    return v;
  }
  // The top-level array `name` (empty if absent).
  const Json& top_array(const char* name) const {
    static const Json kEmpty = Json::array();
    const Json* a = member(*root_, name);
    if (!a) return kEmpty;
    if (!a->is_array()) fail(name, "expected an array, got " + type_name(*a));
    return *a;
  }
  uint64_t as_index(const Json& v, const std::string& where) const {
    if (v.is_number_unsigned()) return v.get<uint64_t>();
    if (v.is_number_integer())
      fail(where, "must be >= 0 (got " + std::to_string(v.get<int64_t>()) + ")");
    fail(where, "expected a non-negative integer, got " + type_name(v));
  }
  uint64_t get_index(const Json& object, const char* key, const std::string& where,
                     uint64_t fallback) const {
    const Json* v = member(object, key);
    return v ? as_index(*v, where + "." + key) : fallback;
  }
  // top_array(array)[i] as an object, for the reference `where`.
  const Json& element(const char* array, uint64_t i, const std::string& where) const {
    const Json& a = top_array(array);
    if (i >= a.size()) {
      fail(where, std::string(array) + "[" + std::to_string(i) + "] does not exist (there are " +
                      std::to_string(a.size()) + ")");
    }
    return object_at(a[i], std::string(array) + "[" + std::to_string(i) + "]");
  }
  std::string get_string(const Json& object, const char* key, const std::string& where,
                         const std::string& fallback) const {
    const Json* v = member(object, key);
    if (!v) return fallback;
    if (!v->is_string()) fail(where + "." + key, "expected a string, got " + type_name(*v));
    return v->get<std::string>();
  }
  // `n` finite numbers of the array object[key] into `out` (left as it is when absent).
  void get_numbers(const Json& object, const char* key, const std::string& where, double* out,
                   size_t n) const {
    const Json* v = member(object, key);
    if (!v) return;
    const std::string w = where + "." + key;
    if (!v->is_array() || v->size() != n) {
      fail(w, "expected an array of " + std::to_string(n) + " numbers, got " +
                  (v->is_array() ? std::to_string(v->size()) + " values" : type_name(*v)));
    }
    for (size_t i = 0; i < n; ++i) {
      if (!(*v)[i].is_number() || !std::isfinite((*v)[i].get<double>())) {
        fail(w + "[" + std::to_string(i) + "]", "expected a finite number");
      }
      out[i] = (*v)[i].get<double>();
    }
  }

  void check_asset_and_extensions();
  void load_buffers();
  std::string_view view_bytes(uint64_t view, const std::string& where, uint64_t* stride);
  Accessor accessor(uint64_t index, const std::string& used_as);
  template <class F>
  void for_each_element(const Accessor& a, F&& f) const;
  glm::dmat4 local_transform(const Json& node, const std::string& where) const;
  std::vector<uint32_t> scene_roots();
  uint32_t material(const Json& primitive, const std::string& where,
                    std::vector<Material>& materials);
  Accessor positions(const Json& primitive, const std::string& where);
  uint64_t mesh_cost(uint64_t mesh);
  void add_mesh(uint64_t mesh, const glm::dmat4& world, uint64_t node, Mesh& out,
                std::vector<Material>& materials);

  std::string path_;
  const FileAccess& files_;
  bool glb_;
  std::optional<std::string_view> bin_;
  uint64_t input_bytes_;  // the file and every buffer it reads
  const Json* root_ = nullptr;
  bool quantization_ = false;
  std::vector<std::string> owned_;         // buffers decoded or read from files
  std::vector<std::string_view> buffers_;  // each buffer's byteLength bytes
  std::map<uint64_t, uint64_t> mesh_costs_;
  std::map<int64_t, uint32_t> material_of_;  // glTF material (-1: the default) -> scene index
};

void GltfReader::check_asset_and_extensions() {
  const Json* asset = member(*root_, "asset");
  if (!asset) fail("", "missing required field 'asset' (is it a glTF 2.0 file?)");
  object_at(*asset, "asset");
  const std::string version = get_string(*asset, "version", "asset", "");
  if (version.empty()) fail("asset", "missing required field 'version'");
  const std::string min_version = get_string(*asset, "minVersion", "asset", "");
  if (!version.starts_with("2.") || (!min_version.empty() && min_version != "2.0")) {
    fail("asset.version", quote(min_version.empty() ? version : min_version) +
                              " is not glTF 2.0 (only glTF 2.0 is supported)");
  }
  auto names = [&](const char* key) {
    std::vector<std::string> out;
    const Json& list = top_array(key);
    for (size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) {
        fail(std::string(key) + "[" + std::to_string(i) + "]",
             "expected a string, got " + type_name(list[i]));
      }
      out.push_back(list[i].get<std::string>());
    }
    return out;
  };
  for (const std::string& name : names("extensionsUsed")) {
    quantization_ = quantization_ || name == "KHR_mesh_quantization";
  }
  const std::vector<std::string> required = names("extensionsRequired");
  for (size_t i = 0; i < required.size(); ++i) {
    if (std::find(std::begin(kKnownExtensions), std::end(kKnownExtensions), required[i]) ==
        std::end(kKnownExtensions)) {
      fail("extensionsRequired[" + std::to_string(i) + "]",
           quote(required[i]) +
               " is not supported (vsd implements KHR_mesh_quantization and ignores only "
               "texture extensions)");
    }
  }
}

// Every buffer's bytes, before anything else is read: the copy budget counts them. A file two
// buffers name is read once.
void GltfReader::load_buffers() {
  const Json& buffers = top_array("buffers");
  std::map<std::string, size_t> file_of;  // resolved path -> owned_ index
  for (size_t b = 0; b < buffers.size(); ++b) {
    const std::string w = "buffers[" + std::to_string(b) + "]";
    const Json& buffer = object_at(buffers[b], w);
    const Json* length = member(buffer, "byteLength");
    if (!length) fail(w, "missing required field 'byteLength'");
    const uint64_t byte_length = as_index(*length, w + ".byteLength");
    const Json* uri_json = member(buffer, "uri");
    std::string_view data;
    if (!uri_json) {
      // §4.4.3.3: the GLB's BIN chunk is the first buffer, the one without a uri.
      if (!glb_) fail(w, "has no uri (only a GLB's first buffer may be its BIN chunk)");
      if (b != 0) fail(w, "has no uri (only buffers[0] may be the GLB's BIN chunk)");
      if (!bin_) fail(w, "has no uri, and the GLB has no BIN chunk");
      data = *bin_;
    } else {
      if (!uri_json->is_string())
        fail(w + ".uri", "expected a string, got " + type_name(*uri_json));
      const std::string uri = uri_json->get<std::string>();
      const std::string wu = w + ".uri " + quote(uri);
      if (uri.starts_with("data:")) {
        // data:[<media type>];base64,<data> (RFC 2397); glTF embeds buffers only in base64.
        const size_t comma = uri.find(',');
        if (comma == std::string::npos ||
            !std::string_view(uri).substr(0, comma).ends_with(";base64")) {
          fail(wu, "is a data: URI without ';base64,' (glTF embeds buffers in base64)");
        }
        std::string decoded;
        decoded.reserve((uri.size() - comma) / 4 * 3 + 3);
        uint32_t bits = 0;
        int nbits = 0;
        size_t padding = 0;
        for (size_t i = comma + 1; i < uri.size(); ++i) {
          if (uri[i] == '=' && (uri.size() - i) <= 2) {
            ++padding;
            continue;
          }
          const int d = base64_digit(uri[i]);
          if (d < 0 || padding > 0) {
            fail(wu, "is not valid base64: " + quote(uri.substr(i, 1)) + " at character " +
                         std::to_string(i));
          }
          bits = (bits << 6) | static_cast<uint32_t>(d);
          nbits += 6;
          if (nbits >= 8) {
            nbits -= 8;
            decoded.push_back(static_cast<char>((bits >> nbits) & 0xff));
          }
        }
        if (nbits >= 6) fail(wu, "is not valid base64 (its length is not possible)");
        owned_.push_back(std::move(decoded));
        data = owned_.back();
      } else {
        // A relative file name with %-escapes (RFC 3986); any other scheme is refused.
        const size_t colon = uri.find(':');
        if (colon != std::string::npos && uri.find_first_of("/?#") > colon) {
          fail(wu, "uses the scheme " + quote(uri.substr(0, colon)) +
                       " (only data: URIs and relative file names are supported)");
        }
        std::string name;
        for (size_t i = 0; i < uri.size(); ++i) {
          if (uri[i] != '%') {
            name.push_back(uri[i]);
            continue;
          }
          const int hi = i + 2 < uri.size() ? hex_digit(uri[i + 1]) : -1;
          const int lo = hi >= 0 ? hex_digit(uri[i + 2]) : -1;
          if (lo < 0) fail(wu, "has a '%' not followed by two hexadecimal digits");
          name.push_back(static_cast<char>(hi * 16 + lo));
          i += 2;
        }
        if (name.find('\0') != std::string::npos) fail(wu, "names a file with a NUL byte");
        const std::string file = files_.resolve(path_, name, path_ + ": " + w + ".uri");
        auto [it, inserted] = file_of.try_emplace(file, owned_.size());
        if (inserted) {
          owned_.push_back(files_.read(file));
          input_bytes_ += owned_.back().size();
        }
        data = owned_[it->second];
      }
    }
    if (data.size() < byte_length) {
      fail(w, "byteLength is " + std::to_string(byte_length) + " but it has only " +
                  std::to_string(data.size()) + " bytes");
    }
    buffers_.push_back(data.substr(0, byte_length));
  }
}

// The bytes of bufferViews[view], checked against its buffer; its byteStride (0 if none).
std::string_view GltfReader::view_bytes(uint64_t view, const std::string& where, uint64_t* stride) {
  const std::string w = "bufferViews[" + std::to_string(view) + "]";
  const Json& v = element("bufferViews", view, where);
  const Json* buffer_json = member(v, "buffer");
  const Json* length_json = member(v, "byteLength");
  if (!buffer_json || !length_json) {
    fail(w,
         std::string("missing required field '") + (buffer_json ? "byteLength" : "buffer") + "'");
  }
  const uint64_t buffer = as_index(*buffer_json, w + ".buffer");
  if (buffer >= buffers_.size()) {
    fail(w + ".buffer", "buffers[" + std::to_string(buffer) + "] does not exist (there are " +
                            std::to_string(buffers_.size()) + ")");
  }
  const uint64_t offset = get_index(v, "byteOffset", w, 0);
  const uint64_t length = as_index(*length_json, w + ".byteLength");
  if (!fits(offset, length, buffers_[buffer].size())) {
    fail(w, "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                " run past the end of buffers[" + std::to_string(buffer) + "] (" +
                std::to_string(buffers_[buffer].size()) + " bytes)");
  }
  *stride = get_index(v, "byteStride", w, 0);
  if (*stride != 0 && (*stride < 4 || *stride > 252)) {
    fail(w + ".byteStride", "must be in [4, 252] (got " + std::to_string(*stride) + ")");
  }
  return buffers_[buffer].substr(offset, length);
}

// accessors[index], used as `used_as` (SCALAR or VEC3 only: what vsd reads), checked against the
// bytes of its buffer views.
Accessor GltfReader::accessor(uint64_t index, const std::string& used_as) {
  Accessor a;
  a.where = "accessors[" + std::to_string(index) + "]";
  const Json& json = element("accessors", index, used_as);
  const std::string& w = a.where;
  const Json* code_json = member(json, "componentType");
  const Json* count_json = member(json, "count");
  if (!code_json || !count_json || !member(json, "type")) {
    fail(w, std::string("missing required field '") +
                (!code_json    ? "componentType"
                 : !count_json ? "count"
                               : "type") +
                "'");
  }
  const uint64_t code = as_index(*code_json, w + ".componentType");
  for (const ComponentType& t : kComponentTypes) {
    if (t.code == code) a.type = &t;
  }
  if (!a.type) fail(w + ".componentType", std::to_string(code) + " is not a glTF component type");
  const std::string type = get_string(json, "type", w, "");
  static const std::map<std::string, size_t> kTypes = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
  const auto t = kTypes.find(type);
  if (t == kTypes.end()) fail(w + ".type", quote(type) + " is not a glTF accessor type");
  a.components = t->second;
  a.kind = type + " " + a.type->name;
  const Json* normalized = member(json, "normalized");
  if (normalized && !normalized->is_boolean()) {
    fail(w + ".normalized", "expected true or false, got " + type_name(*normalized));
  }
  a.normalized = normalized && normalized->get<bool>();
  a.count = as_index(*count_json, w + ".count");
  if (a.count == 0) fail(w + ".count", "must be >= 1");
  if (a.count > UINT32_MAX) {
    fail(w + ".count", std::to_string(a.count) + " elements are more than vsd reads (2^32 - 1)");
  }
  const uint64_t element_size = a.element_size();
  if (const Json* view = member(json, "bufferView")) {
    uint64_t stride = 0;
    const std::string_view bytes = view_bytes(as_index(*view, w + ".bufferView"), w, &stride);
    a.stride = stride ? stride : element_size;
    if (a.stride < element_size) {
      fail(w, "its buffer view's byteStride " + std::to_string(a.stride) +
                  " is smaller than an element (" + std::to_string(element_size) + " bytes)");
    }
    const uint64_t offset = get_index(json, "byteOffset", w, 0);
    // The last element ends at offset + stride * (count - 1) + element size; count < 2^32 and
    // stride <= 252, so the product cannot overflow.
    if (!fits(offset, a.stride * (a.count - 1) + element_size, bytes.size())) {
      fail(w, std::to_string(a.count) + " elements of " + std::to_string(element_size) +
                  " bytes every " + std::to_string(a.stride) + " from byte " +
                  std::to_string(offset) + " run past the end of its buffer view (" +
                  std::to_string(bytes.size()) + " bytes)");
    }
    a.data = bytes.substr(offset);
  } else if (member(json, "byteOffset")) {
    fail(w + ".byteOffset", "is given without a bufferView");
  }
  if (const Json* sparse_json = member(json, "sparse")) {
    const std::string ws = w + ".sparse";
    const Json& sparse = object_at(*sparse_json, ws);
    const Json* count = member(sparse, "count");
    const Json* indices = member(sparse, "indices");
    const Json* values = member(sparse, "values");
    if (!count || !indices || !values) {
      fail(ws, std::string("missing required field '") +
                   (!count     ? "count"
                    : !indices ? "indices"
                               : "values") +
                   "'");
    }
    a.sparse_count = as_index(*count, ws + ".count");
    if (a.sparse_count == 0 || a.sparse_count > a.count) {
      fail(ws + ".count", "must be in [1, " + std::to_string(a.count) + "] (got " +
                              std::to_string(a.sparse_count) + ")");
    }
    // Tightly packed indices (unsigned byte, short or int) and values, each in a buffer view.
    auto packed = [&](const Json& part_json, const std::string& wp, uint64_t size) {
      const Json& part = object_at(part_json, wp);
      const Json* view = member(part, "bufferView");
      if (!view) fail(wp, "missing required field 'bufferView'");
      uint64_t ignored = 0;
      const std::string_view bytes = view_bytes(as_index(*view, wp + ".bufferView"), wp, &ignored);
      const uint64_t offset = get_index(part, "byteOffset", wp, 0);
      if (!fits(offset, a.sparse_count * size, bytes.size())) {
        fail(wp, std::to_string(a.sparse_count) + " elements of " + std::to_string(size) +
                     " bytes from byte " + std::to_string(offset) +
                     " run past the end of its buffer view (" + std::to_string(bytes.size()) +
                     " bytes)");
      }
      return bytes.substr(offset, a.sparse_count * size);
    };
    const std::string wi = ws + ".indices";
    const uint64_t index_code = get_index(object_at(*indices, wi), "componentType", wi, 0);
    for (const ComponentType& ct : kComponentTypes) {
      if (ct.code == index_code && (ct.code == 5121 || ct.code == 5123 || ct.code == 5125)) {
        a.sparse_index_type = &ct;
      }
    }
    if (!a.sparse_index_type) {
      fail(wi + ".componentType", "must be 5121, 5123 or 5125 (unsigned byte, short or int)");
    }
    a.sparse_indices = packed(*indices, wi, a.sparse_index_type->size);
    a.sparse_values = packed(*values, ws + ".values", element_size);
    // §3.6.2.3: strictly increasing, and each names an element of the accessor.
    uint64_t previous = 0;
    for (uint64_t k = 0; k < a.sparse_count; ++k) {
      const auto i = static_cast<uint64_t>(
          component(a.sparse_index_type->code,
                    reinterpret_cast<const unsigned char*>(a.sparse_indices.data()) +
                        k * a.sparse_index_type->size,
                    false));
      if (i >= a.count || (k > 0 && i <= previous)) {
        fail(wi + "[" + std::to_string(k) + "]",
             i >= a.count ? "index " + std::to_string(i) + " out of range (" +
                                std::to_string(a.count) + " elements)"
                          : "index " + std::to_string(i) + " does not increase (indices[" +
                                std::to_string(k - 1) + "] is " + std::to_string(previous) + ")");
      }
      previous = i;
    }
  }
  return a;
}

// f(i, bytes of element i) for every element in order: the view's, zeros without one, the sparse
// values where the sparse indices say.
template <class F>
void GltfReader::for_each_element(const Accessor& a, F&& f) const {
  const unsigned char zeros[16 * 4] = {};
  const auto* base = reinterpret_cast<const unsigned char*>(a.data.data());
  const auto* values = reinterpret_cast<const unsigned char*>(a.sparse_values.data());
  const auto* indices = reinterpret_cast<const unsigned char*>(a.sparse_indices.data());
  uint64_t k = 0;  // next sparse entry
  uint64_t next_sparse =
      a.sparse_count == 0
          ? a.count
          : static_cast<uint64_t>(component(a.sparse_index_type->code, indices, false));
  for (uint64_t i = 0; i < a.count; ++i) {
    if (i == next_sparse) {
      f(i, values + k * a.element_size());
      ++k;
      next_sparse =
          k == a.sparse_count
              ? a.count
              : static_cast<uint64_t>(component(a.sparse_index_type->code,
                                                indices + k * a.sparse_index_type->size, false));
    } else {
      f(i, base ? base + i * a.stride : zeros);
    }
  }
}

glm::dmat4 GltfReader::local_transform(const Json& node, const std::string& where) const {
  if (member(node, "matrix")) {
    if (member(node, "translation") || member(node, "rotation") || member(node, "scale")) {
      fail(where, "has both a matrix and translation, rotation or scale");
    }
    glm::dmat4 m;
    get_numbers(node, "matrix", where, glm::value_ptr(m), 16);  // column-major, as glm
    if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1) {
      fail(where + ".matrix", "its last row must be 0, 0, 0, 1 (node matrices are affine)");
    }
    return m;
  }
  double t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
  get_numbers(node, "translation", where, t, 3);
  get_numbers(node, "rotation", where, r, 4);
  get_numbers(node, "scale", where, s, 3);
  glm::dquat q(r[3], r[0], r[1], r[2]);
  if (glm::length(q) == 0) fail(where + ".rotation", "is not a unit quaternion (it is zero)");
  q = glm::normalize(q);  // exporters round to a few digits
  return glm::translate(glm::dmat4(1.0), glm::dvec3(t[0], t[1], t[2])) * glm::mat4_cast(q) *
         glm::scale(glm::dmat4(1.0), glm::dvec3(s[0], s[1], s[2]));
}

// The default scene's root nodes (the first scene without one, every root node without scenes),
// after checking that the nodes form trees (§3.5.3: one parent at most, no cycles) no deeper
// than the limit.
std::vector<uint32_t> GltfReader::scene_roots() {
  const Json& nodes = top_array("nodes");
  if (nodes.size() > kMaxNodes) {
    fail("nodes", std::to_string(nodes.size()) + " nodes are over the limit of " +
                      std::to_string(kMaxNodes));
  }
  const auto n = static_cast<uint32_t>(nodes.size());
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> parent(n, kNone);
  for (uint32_t i = 0; i < n; ++i) {
    const std::string w = "nodes[" + std::to_string(i) + "]";
    const Json* children = member(object_at(nodes[i], w), "children");
    if (!children) continue;
    if (!children->is_array())
      fail(w + ".children", "expected an array, got " + type_name(*children));
    for (size_t k = 0; k < children->size(); ++k) {
      const std::string wc = w + ".children[" + std::to_string(k) + "]";
      const uint64_t c = as_index((*children)[k], wc);
      if (c >= n)
        fail(wc, "nodes[" + std::to_string(c) + "] does not exist (there are " + std::to_string(n) +
                     ")");
      if (parent[c] == i) fail(wc, "lists nodes[" + std::to_string(c) + "] a second time");
      if (parent[c] != kNone) {
        fail(wc, "nodes[" + std::to_string(c) + "] is already a child of nodes[" +
                     std::to_string(parent[c]) + "] (a glTF node has at most one parent)");
      }
      parent[c] = i;
    }
  }
  // Depth of every node from the parentless ones, by a walk that cannot loop: with one parent
  // each, a node left unreached lies on (or under) a cycle.
  std::vector<uint32_t> depth(n, kNone);
  std::vector<uint32_t> stack;
  for (uint32_t i = 0; i < n; ++i) {
    if (parent[i] != kNone) continue;
    depth[i] = 0;
    stack.push_back(i);
    while (!stack.empty()) {
      const uint32_t node = stack.back();
      stack.pop_back();
      if (depth[node] >= kMaxNodeDepth) {
        fail("nodes[" + std::to_string(node) + "]", "is nested " + std::to_string(depth[node] + 1) +
                                                        " deep, over the limit of " +
                                                        std::to_string(kMaxNodeDepth));
      }
      if (const Json* children = member(nodes[node], "children")) {
        for (const Json& c : *children) {
          depth[c.get<uint64_t>()] = depth[node] + 1;
          stack.push_back(static_cast<uint32_t>(c.get<uint64_t>()));
        }
      }
    }
  }
  for (uint32_t i = 0; i < n; ++i) {
    if (depth[i] == kNone) {
      fail("nodes[" + std::to_string(i) + "]",
           "is in (or under) a cycle of children (glTF nodes form trees)");
    }
  }

  std::vector<uint32_t> roots;
  const Json& scenes = top_array("scenes");
  if (const Json* scene = member(*root_, "scene"); scene || !scenes.empty()) {
    const uint64_t s = scene ? as_index(*scene, "scene") : 0;
    const std::string w = "scenes[" + std::to_string(s) + "]";
    const Json* list = member(element("scenes", s, "scene"), "nodes");
    if (list && !list->is_array()) fail(w + ".nodes", "expected an array, got " + type_name(*list));
    std::vector<bool> listed(n, false);
    for (size_t k = 0; list && k < list->size(); ++k) {
      const std::string wk = w + ".nodes[" + std::to_string(k) + "]";
      const uint64_t r = as_index((*list)[k], wk);
      if (r >= n)
        fail(wk, "nodes[" + std::to_string(r) + "] does not exist (there are " + std::to_string(n) +
                     ")");
      if (parent[r] != kNone) {
        fail(wk, "nodes[" + std::to_string(r) + "] is not a root node (it is a child of nodes[" +
                     std::to_string(parent[r]) + "])");
      }
      if (listed[r]) fail(wk, "lists nodes[" + std::to_string(r) + "] a second time");
      listed[r] = true;
      roots.push_back(static_cast<uint32_t>(r));
    }
  } else {
    for (uint32_t i = 0; i < n; ++i) {
      if (parent[i] == kNone) roots.push_back(i);
    }
  }
  return roots;
}

uint32_t GltfReader::material(const Json& primitive, const std::string& where,
                              std::vector<Material>& materials) {
  const Json* index_json = member(primitive, "material");
  const int64_t index =
      index_json ? static_cast<int64_t>(as_index(*index_json, where + ".material")) : -1;
  const auto [it, inserted] =
      material_of_.try_emplace(index, static_cast<uint32_t>(materials.size()));
  if (!inserted) return it->second;
  // §3.9.6: without a material, the default: white, opaque.
  Material m;
  m.name = "glTF default";
  m.base_color = glm::vec3(1.0f);
  if (index >= 0) {
    const std::string w = "materials[" + std::to_string(index) + "]";
    const Json& json = element("materials", static_cast<uint64_t>(index), where + ".material");
    m.name = get_string(json, "name", w, "");
    if (m.name.empty()) m.name = "material " + std::to_string(index);
    double factor[4] = {1, 1, 1, 1};
    if (const Json* pbr = member(json, "pbrMetallicRoughness")) {
      get_numbers(object_at(*pbr, w + ".pbrMetallicRoughness"), "baseColorFactor",
                  w + ".pbrMetallicRoughness", factor, 4);
    }
    for (int k = 0; k < 4; ++k) {
      if (factor[k] < 0 || factor[k] > 1) {
        fail(w + ".pbrMetallicRoughness.baseColorFactor[" + std::to_string(k) + "]",
             "must be in [0, 1] (got " + std::to_string(factor[k]) + ")");
      }
    }
    m.base_color = glm::vec3(glm::dvec3(factor[0], factor[1], factor[2]));
    // §3.9.4: OPAQUE ignores alpha; MASK draws what is at least alphaCutoff, fully.
    const std::string mode = get_string(json, "alphaMode", w, "OPAQUE");
    double cutoff = 0.5;
    if (const Json* c = member(json, "alphaCutoff")) {
      if (!c->is_number() || c->get<double>() < 0)
        fail(w + ".alphaCutoff", "must be a number >= 0");
      cutoff = c->get<double>();
    }
    if (mode == "BLEND") {
      m.opacity = static_cast<float>(factor[3]);
    } else if (mode == "MASK") {
      m.opacity = factor[3] >= cutoff ? 1.0f : 0.0f;
    } else if (mode != "OPAQUE") {
      fail(w + ".alphaMode", quote(mode) + " is not OPAQUE, MASK or BLEND");
    }
  }
  materials.push_back(m);
  return it->second;
}

// The POSITION accessor of `primitive` (at `where`), checked: VEC3 float, or with
// KHR_mesh_quantization VEC3 of (normalized or not) bytes or shorts.
Accessor GltfReader::positions(const Json& primitive, const std::string& where) {
  const Json* attributes = member(primitive, "attributes");
  const Json* position =
      attributes ? member(object_at(*attributes, where + ".attributes"), "POSITION") : nullptr;
  if (!position) fail(where, "has no POSITION attribute");
  const std::string w = where + ".attributes.POSITION";
  Accessor a = accessor(as_index(*position, w), w);
  if (a.components != 3 || (a.type->code != 5126 && (!quantization_ || a.type->size > 2))) {
    fail(w, a.where + " is " + a.kind +
                "; positions must be VEC3 float (or VEC3 of bytes or shorts in a file that "
                "uses KHR_mesh_quantization)");
  }
  return a;
}

// The primitives of meshes[mesh], checked (modes, accessors), and the positions plus corners one
// copy of it adds to the result.
uint64_t GltfReader::mesh_cost(uint64_t mesh) {
  if (const auto it = mesh_costs_.find(mesh); it != mesh_costs_.end()) return it->second;
  const std::string w = "meshes[" + std::to_string(mesh) + "]";
  const Json& json = element("meshes", mesh, w);
  const Json* primitives = member(json, "primitives");
  if (!primitives || !primitives->is_array() || primitives->empty()) {
    fail(w + ".primitives", "expected an array of one or more primitives");
  }
  uint64_t cost = 0;
  for (size_t p = 0; p < primitives->size(); ++p) {
    const std::string wp = w + ".primitives[" + std::to_string(p) + "]";
    const Json& primitive = object_at((*primitives)[p], wp);
    const uint64_t mode = get_index(primitive, "mode", wp, 4);
    static const char* const kModes[] = {"points", "lines", "line loop", "line strip"};
    if (mode < 4) {
      fail(wp, "mode " + std::to_string(mode) + " (" + kModes[mode] +
                   ") is not supported (faces need triangles: modes 4, 5 and 6)");
    }
    if (mode > 6) fail(wp + ".mode", std::to_string(mode) + " is not a glTF primitive mode");
    const uint64_t count = positions(primitive, wp).count;
    const Json* indices = member(primitive, "indices");
    const uint64_t n =
        indices ? accessor(as_index(*indices, wp + ".indices"), wp + ".indices").count : count;
    const std::string what = indices ? " indices" : " vertices (it has no indices)";
    if (mode == 4 && n % 3 != 0) {
      fail(wp, "has " + std::to_string(n) + what + ", not a multiple of 3 (mode 4, triangles)");
    }
    if (n < 3) fail(wp, "has " + std::to_string(n) + what + " (a triangle needs 3)");
    if (member(primitive, "targets") && !all_zero(member(json, "weights"))) {
      fail(wp, "has morph targets with non-zero weights (meshes[" + std::to_string(mesh) +
                   "].weights), which vsd does not apply");
    }
    cost += count + (mode == 4 ? n : 3 * (n - 2));
  }
  mesh_costs_[mesh] = cost;
  return cost;
}

// One copy of meshes[mesh], placed by `world`, appended to `out`.
void GltfReader::add_mesh(uint64_t mesh, const glm::dmat4& world, uint64_t node, Mesh& out,
                          std::vector<Material>& materials) {
  const std::string w = "meshes[" + std::to_string(mesh) + "]";
  const Json& primitives = top_array("meshes")[mesh]["primitives"];
  const bool identity = world == glm::dmat4(1.0);
  const bool mirrored = glm::determinant(world) < 0;
  std::vector<uint32_t> corners;
  for (size_t p = 0; p < primitives.size(); ++p) {
    const std::string wp = w + ".primitives[" + std::to_string(p) + "]";
    const Json& primitive = primitives[p];
    const uint64_t mode = get_index(primitive, "mode", wp, 4);
    const std::string wpos = wp + ".attributes.POSITION";
    const Accessor pos = positions(primitive, wp);
    const size_t base = out.positions.size();
    for_each_element(pos, [&](uint64_t i, const unsigned char* e) {
      glm::dvec3 v;
      for (int k = 0; k < 3; ++k)
        v[k] = component(pos.type->code, e + k * pos.type->size, pos.normalized);
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        fail(wpos + "[" + std::to_string(i) + "]", "has a non-finite coordinate");
      }
      const glm::dvec3 q = identity ? v : glm::dvec3(world * glm::dvec4(v, 1.0));
      const glm::vec3 f(q);
      if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z)) {
        fail(wpos + "[" + std::to_string(i) + "]",
             "is beyond float range once placed by nodes[" + std::to_string(node) + "]");
      }
      out.positions.push_back(f);
    });
    corners.clear();
    if (const Json* indices = member(primitive, "indices")) {
      const std::string wi = wp + ".indices";
      const Accessor idx = accessor(indices->get<uint64_t>(), wi);
      const uint32_t code = idx.type->code;
      if (idx.components != 1 || !(code == 5121 || code == 5123 || code == 5125) ||
          idx.normalized) {
        fail(wi, idx.where + " is " + (idx.normalized ? "normalized " : "") + idx.kind +
                     "; indices must be SCALAR unsigned byte, short or int");
      }
      corners.reserve(idx.count);
      for_each_element(idx, [&](uint64_t k, const unsigned char* e) {
        const auto i = static_cast<uint64_t>(component(code, e, false));
        if (i >= pos.count) {
          fail(wi + "[" + std::to_string(k) + "]", "index " + std::to_string(i) +
                                                       " out of range (" +
                                                       std::to_string(pos.count) + " positions)");
        }
        corners.push_back(static_cast<uint32_t>(i));
      });
    } else {
      for (uint32_t i = 0; i < pos.count; ++i) corners.push_back(i);
    }
    const uint32_t material_index = material(primitive, wp, materials);
    auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
      if (mirrored) std::swap(b, c);  // the first corner stays first
      for (uint32_t i : {a, b, c}) out.indices.push_back(static_cast<uint32_t>(base + i));
      out.face_offsets.push_back(static_cast<uint32_t>(out.indices.size()));
      out.face_material.push_back(material_index);
    };
    // §3.7.2.1: strip triangle i is (i, i + 1, i + 2), every other one turned to keep the
    // winding; a fan's triangles share corner 0.
    for (size_t t = 0; mode == 4 && t + 2 < corners.size(); t += 3) {
      triangle(corners[t], corners[t + 1], corners[t + 2]);
    }
    for (size_t t = 0; mode == 5 && t + 2 < corners.size(); ++t) {
      if (t % 2 == 0) {
        triangle(corners[t], corners[t + 1], corners[t + 2]);
      } else {
        triangle(corners[t], corners[t + 2], corners[t + 1]);
      }
    }
    for (size_t t = 1; mode == 6 && t + 1 < corners.size(); ++t) {
      triangle(corners[0], corners[t], corners[t + 1]);
    }
  }
}

Mesh GltfReader::read(const Json& root, std::vector<Material>& materials) {
  root_ = &object_at(root, "the top level");
  check_asset_and_extensions();
  load_buffers();
  const std::vector<uint32_t> roots = scene_roots();

  // The walk: depth first, children in order, with each node's world transform.
  struct Instance {
    uint64_t mesh, node;
    glm::dmat4 world;
  };
  std::vector<Instance> instances;
  const Json& nodes = top_array("nodes");
  std::vector<std::pair<uint32_t, uint32_t>> stack;  // node, depth
  std::vector<glm::dmat4> path;                      // world transforms of the current branch
  for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.emplace_back(*r, 0);
  const uint64_t budget = std::max(kMinCopyBudget, input_bytes_);
  uint64_t total = 0;
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    const std::string w = "nodes[" + std::to_string(node) + "]";
    const Json& json = nodes[node];
    path.resize(depth);
    path.push_back((depth == 0 ? glm::dmat4(1.0) : path.back()) * local_transform(json, w));
    if (const Json* ext = member(json, "extensions");
        ext && member(*ext, "EXT_mesh_gpu_instancing")) {
      fail(w, "uses EXT_mesh_gpu_instancing, which vsd does not implement");
    }
    if (const Json* mesh = member(json, "mesh")) {
      const uint64_t m = as_index(*mesh, w + ".mesh");
      total += mesh_cost(m);
      if (!all_zero(member(json, "weights"))) {
        for (const Json& primitive : top_array("meshes")[m]["primitives"]) {
          if (member(primitive, "targets")) {
            fail(w + ".weights", "non-zero weights of morph targets, which vsd does not apply");
          }
        }
      }
      if (total > budget || total > UINT32_MAX) {
        fail(w, "the nodes so far place " + std::to_string(total) +
                    " positions and corners, over the limit of " + std::to_string(budget) +
                    " (the larger of 2^25 and the bytes read; each node makes its own copy of "
                    "its mesh)");
      }
      instances.push_back({m, node, path.back()});
    }
    if (const Json* children = member(json, "children")) {
      for (auto c = children->rbegin(); c != children->rend(); ++c) {
        stack.emplace_back(static_cast<uint32_t>(c->get<uint64_t>()), depth + 1);
      }
    }
  }

  Mesh mesh;
  mesh.name = path_;
  for (const Instance& instance : instances) {
    add_mesh(instance.mesh, instance.world, instance.node, mesh, materials);
  }
  return mesh;
}

}  // namespace

Mesh read_gltf(const std::string& path, std::string_view text, std::vector<Material>& materials,
               const FileAccess& files) {
  std::string_view body = text;
  if (body.starts_with("\xEF\xBB\xBF")) body.remove_prefix(3);  // a UTF-8 byte-order mark
  while (!body.empty() && (is_space(body.front()) || body.front() == '\n')) body.remove_prefix(1);
  if (body.starts_with("glTF"))
    throw Error(path + ": is a binary glTF (GLB), not a glTF JSON file (name it .glb)");
  if (!body.starts_with("{")) {
    throw Error(path + ": not a glTF file (it starts with " + quote(first_line(text)) + ")");
  }
  return GltfReader(path, files, false, std::nullopt, text.size())
      .read(parse_strict_json(path, text), materials);
}

Mesh read_glb(const std::string& path, std::string_view bytes, std::vector<Material>& materials,
              const FileAccess& files) {
  auto fail = [&](const std::string& reason) -> void { throw Error(path + ": " + reason); };
  if (!bytes.starts_with("glTF")) {
    fail("not a GLB file (it starts with " + quote(first_line(bytes)) + ")");
  }
  // §4.4: a 12-byte header (magic, version, length), then chunks of (length, type, data).
  if (bytes.size() < 12)
    fail("truncated GLB header (" + std::to_string(bytes.size()) + " of 12 bytes)");
  if (read_u32(bytes, 4) != 2) {
    fail("GLB version " + std::to_string(read_u32(bytes, 4)) +
         " is not supported (only 2: glTF 2.0)");
  }
  if (read_u32(bytes, 8) != bytes.size()) {
    fail("the GLB header says " + std::to_string(read_u32(bytes, 8)) + " bytes, the file has " +
         std::to_string(bytes.size()));
  }
  constexpr uint32_t kJson = 0x4E4F534A, kBin = 0x004E4942;
  std::optional<std::string_view> json, bin;
  for (size_t at = 12, chunk = 0; at < bytes.size(); ++chunk) {
    const std::string which =
        "chunk " + std::to_string(chunk) + " (at byte " + std::to_string(at) + ")";
    if (bytes.size() - at < 8) fail(which + ": truncated chunk header");
    const uint32_t length = read_u32(bytes, at), type = read_u32(bytes, at + 4);
    if (length > bytes.size() - at - 8) {
      fail(which + ": says " + std::to_string(length) + " bytes, only " +
           std::to_string(bytes.size() - at - 8) + " follow");
    }
    const std::string_view data = bytes.substr(at + 8, length);
    if (chunk == 0 && type != kJson) fail(which + ": the first chunk must be JSON");
    if (chunk == 0) json = data;
    if (chunk > 0 && type == kJson) fail(which + ": a second JSON chunk");
    if (type == kBin) {
      if (chunk != 1) fail(which + ": a BIN chunk must come second, right after the JSON");
      bin = data;
    }
    at += 8 + size_t{length};  // other chunk types are ignored (§4.4.3.1)
  }
  if (!json) fail("has no JSON chunk");
  return GltfReader(path, files, true, bin, bytes.size())
      .read(parse_strict_json(path, *json), materials);
}

}  // namespace vsd::io
