// A strict PLY reader (ASCII, binary little- and big-endian). assimp 5.2.5 hangs on a header
// without end_header and silently fills truncated or short records with zeros, so PLY gets a reader
// of its own. The 'vertex' element gives x, y, z; the 'face' element's vertex_indices (or
// vertex_index) list gives polygons, kept whole and in file order. Other properties and elements
// (colours, normals, edges, materials) are read past and ignored; triangle strips are rejected.
// ASCII errors name the line, binary ones the byte offset.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"

namespace vsd::io {

namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct TypeInfo {
  const char* name;
  const char* alias;
  Type type;
  size_t size;
  double min, max;  // of an integer type
};

constexpr TypeInfo kTypes[] = {
    {"char", "int8", Type::kInt8, 1, -128.0, 127.0},
    {"uchar", "uint8", Type::kUint8, 1, 0.0, 255.0},
    {"short", "int16", Type::kInt16, 2, -32768.0, 32767.0},
    {"ushort", "uint16", Type::kUint16, 2, 0.0, 65535.0},
    {"int", "int32", Type::kInt32, 4, -2147483648.0, 2147483647.0},
    {"uint", "uint32", Type::kUint32, 4, 0.0, 4294967295.0},
    {"float", "float32", Type::kFloat32, 4, 0.0, 0.0},
    {"double", "float64", Type::kFloat64, 8, 0.0, 0.0},
};

const TypeInfo* find_type(std::string_view name) {
  for (const TypeInfo& t : kTypes) {
    if (name == t.name || name == t.alias) return &t;
  }
  return nullptr;
}

bool is_float(const TypeInfo& t) { return t.type == Type::kFloat32 || t.type == Type::kFloat64; }

struct Property {
  std::string name;
  const TypeInfo* type = nullptr;        // of the value, or of a list's items
  const TypeInfo* count_type = nullptr;  // set for a list
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { kAscii, kLittleEndian, kBigEndian };

// Reads the values of one record after another, from ASCII lines or from binary data.
class Source {
 public:
  Source(const std::string& path, Encoding encoding, LineReader& lines, std::string_view file)
      : path_(path),
        encoding_(encoding),
        lines_(lines),
        file_(file),
        pos_(file.size() - lines.rest().size()) {}

  [[noreturn]] void fail(const std::string& reason) const {
    if (encoding_ == Encoding::kAscii) fail_at(path_, lines_.number(), reason);
    throw Error(path_ + ": " + reason + " (at byte " + std::to_string(pos_) + ")");
  }

  // "face 12", for messages.
  std::string record() const { return element_->name + " " + std::to_string(record_); }

  // Starts record r of element e; false at the end of the data.
  bool begin_record(const Element& e, uint64_t r) {
    element_ = &e;
    record_ = r;
    if (encoding_ != Encoding::kAscii) return pos_ < file_.size();
    std::string_view line;
    while (lines_.next_raw(line)) {
      line = trim(line);
      if (!line.empty()) {
        tokens_ = Tokens(line);
        return true;
      }
    }
    return false;
  }

  // Ends a record: an ASCII line must have no values left.
  void end_record() {
    if (encoding_ == Encoding::kAscii && !tokens_.rest().empty()) {
      fail(record() + " has more values than the header declares (" + quote(tokens_.rest()) +
           " left over)");
    }
  }

  // One value of `type` (of property `name`) as a double, exact for every PLY type.
  double read(const TypeInfo& type, const std::string& name) {
    if (encoding_ == Encoding::kAscii) return read_ascii(type, name);
    if (file_.size() - pos_ < type.size) fail("unexpected end of file in " + record() + " " + name);
    unsigned char b[8];
    std::memcpy(b, file_.data() + pos_, type.size);
    pos_ += type.size;
    const bool little = std::endian::native == std::endian::little;
    if ((encoding_ == Encoding::kLittleEndian) != little) std::reverse(b, b + type.size);
    switch (type.type) {
      case Type::kInt8:
        return static_cast<int8_t>(b[0]);
      case Type::kUint8:
        return b[0];
      case Type::kInt16:
        return load<int16_t>(b);
      case Type::kUint16:
        return load<uint16_t>(b);
      case Type::kInt32:
        return load<int32_t>(b);
      case Type::kUint32:
        return load<uint32_t>(b);
      case Type::kFloat32:
        return load<float>(b);
      case Type::kFloat64:
        return load<double>(b);
    }
    return 0;
  }

  // Content after the last element: ASCII may only have blank lines left, binary nothing.
  bool has_trailing_content() {
    if (encoding_ != Encoding::kAscii) return pos_ < file_.size();
    std::string_view line;
    while (lines_.next_raw(line)) {
      if (!trim(line).empty()) return true;
    }
    return false;
  }

 private:
  template <class T>
  static double load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }

  double read_ascii(const TypeInfo& type, const std::string& name) {
    std::string_view t;
    if (!tokens_.next(t)) fail(record() + " " + name + " is missing (the line ends early)");
    if (is_float(type)) {
      // Coordinates end up as floats; parsing straight to float rounds once.
      float f = 0;
      if (!parse_float(t, f)) fail(record() + " " + name + ": " + quote(t) + " is not a number");
      if (std::isinf(f)) {
        // Beyond float range: return the double, so a coordinate says how big it was.
        double d = f;
        std::from_chars(t.data(), t.data() + t.size(), d);
        return d;
      }
      return f;
    }
    int64_t i = 0;
    if (!parse_int(t, i)) fail(record() + " " + name + ": " + quote(t) + " is not an integer");
    const double d = static_cast<double>(i);
    if (d < type.min || d > type.max) {
      fail(record() + " " + name + ": " + quote(t) + " does not fit its type '" + type.name + "'");
    }
    return d;
  }

  const std::string& path_;
  Encoding encoding_;
  LineReader& lines_;
  std::string_view file_;
  size_t pos_;  // binary: offset of the next value in file_
  Tokens tokens_{std::string_view()};
  const Element* element_ = nullptr;
  uint64_t record_ = 0;
};

}  // namespace

Mesh read_ply(const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line, token;
  auto fail = [&](const std::string& reason) { fail_at(path, lines.number(), reason); };

  if (!lines.next_raw(line) || trim(line) != "ply") {
    fail("not a PLY file (first line " + quote(trim(line)) + ")");
  }
  Encoding encoding = Encoding::kAscii;
  bool has_format = false, ended = false;
  std::vector<Element> elements;
  while (!ended && lines.next_raw(line)) {
    Tokens tokens(line);
    if (!tokens.next(token) || token == "comment" || token == "obj_info") continue;
    if (token == "format") {
      std::string_view kind, version;
      tokens.next(kind);
      tokens.next(version);
      if (kind == "ascii") {
        encoding = Encoding::kAscii;
      } else if (kind == "binary_little_endian") {
        encoding = Encoding::kLittleEndian;
      } else if (kind == "binary_big_endian") {
        encoding = Encoding::kBigEndian;
      } else {
        fail("unknown format " + quote(kind) + " (ascii, binary_little_endian, binary_big_endian)");
      }
      if (version != "1.0") fail("unsupported PLY version " + quote(version) + " (only 1.0)");
      has_format = true;
    } else if (token == "element") {
      Element e;
      std::string_view name, count;
      tokens.next(name);
      tokens.next(count);
      int64_t n = 0;
      if (name.empty() || !parse_int(count, n) || n < 0 || !tokens.rest().empty()) {
        fail("expected 'element NAME COUNT', got " + quote(trim(line)));
      }
      e.name = name;
      e.count = static_cast<uint64_t>(n);
      // Which one the data means would be a guess.
      for (const Element& other : elements) {
        if (other.name == e.name) fail("a second element named " + quote(name));
      }
      elements.push_back(std::move(e));
    } else if (token == "property") {
      if (elements.empty()) fail("a property before the first element");
      Property p;
      std::string_view type, name;
      tokens.next(type);
      if (type == "list") {
        std::string_view count_type;
        tokens.next(count_type);
        tokens.next(type);
        p.count_type = find_type(count_type);
        if (!p.count_type || is_float(*p.count_type)) {
          fail("list count type " + quote(count_type) + " is not an integer type");
        }
      }
      p.type = find_type(type);
      if (!p.type) fail("unknown property type " + quote(type));
      tokens.next(name);
      if (name.empty() || !tokens.rest().empty()) {
        fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME', got " +
             quote(trim(line)));
      }
      p.name = name;
      for (const Property& other : elements.back().properties) {
        if (other.name == p.name) {
          fail("element " + quote(elements.back().name) + " has a second property named " +
               quote(name));
        }
      }
      elements.back().properties.push_back(std::move(p));
    } else if (token == "end_header") {
      ended = true;
    } else {
      fail("unknown header line " + quote(trim(line)));
    }
  }
  if (!ended) fail("unexpected end of file in the header (no end_header)");
  if (!has_format) fail("the header has no 'format' line");

  // Where x, y, z and the corner list sit in their elements.
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int xyz[3] = {-1, -1, -1};
  int corners = -1;
  for (const Element& e : elements) {
    if (e.name == "tristrips") fail("triangle strips ('tristrips') are not supported");
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
  }
  if (!vertex) fail("the header declares no 'vertex' element");
  if (vertex->count > UINT32_MAX) fail("too many vertices");
  constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (size_t i = 0; i < vertex->properties.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (vertex->properties[i].name != kAxes[k]) continue;
      if (vertex->properties[i].count_type) {
        fail(std::string("vertex property ") + kAxes[k] + " is a list");
      }
      xyz[k] = static_cast<int>(i);
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (xyz[k] < 0) fail(std::string("the vertex element has no '") + kAxes[k] + "' property");
  }
  if (face) {
    for (size_t i = 0; i < face->properties.size(); ++i) {
      const Property& p = face->properties[i];
      if (p.name == "vertex_indices" || p.name == "vertex_index") {
        if (!p.count_type) fail("face property '" + p.name + "' is not a list");
        if (is_float(*p.type)) fail("face property '" + p.name + "' has a non-integer type");
        corners = static_cast<int>(i);
      }
    }
    if (corners < 0) fail("the face element has no 'vertex_indices' list");
  }

  Mesh mesh;
  mesh.name = path;
  const uint32_t nv = static_cast<uint32_t>(vertex->count);
  const std::string range =
      nv == 0 ? "(there are no vertices)" : "(0.." + std::to_string(nv - 1) + ")";
  // A vertex takes at least 3 bytes and a face 4, so a lying header cannot make us reserve much
  // more than the file could hold.
  mesh.positions.reserve(std::min<size_t>(nv, text.size() / 3));
  if (face) mesh.face_offsets.reserve(std::min<size_t>(face->count, text.size() / 4) + 1);

  Source source(path, encoding, lines, text);
  for (const Element& e : elements) {
    for (uint64_t r = 0; r < e.count; ++r) {
      if (!source.begin_record(e, r)) {
        source.fail("unexpected end of file: expected " + std::to_string(e.count) + " " + e.name +
                    " records, found " + std::to_string(r));
      }
      glm::vec3 p(0.0f);
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& prop = e.properties[i];
        if (!prop.count_type) {
          const double v = source.read(*prop.type, prop.name);
          if (&e != vertex) continue;
          for (int k = 0; k < 3; ++k) {
            if (xyz[k] != static_cast<int>(i)) continue;
            if (!std::isfinite(v) || std::fabs(v) > std::numeric_limits<float>::max()) {
              char value[32];
              std::snprintf(value, sizeof value, "%g", v);
              source.fail(source.record() + " has a " +
                          (std::isfinite(v) ? "coordinate beyond the float range"
                                            : "non-finite coordinate") +
                          " (" + prop.name + " = " + value + ")");
            }
            p[k] = static_cast<float>(v);
          }
          continue;
        }
        const double n = source.read(*prop.count_type, prop.name);
        const bool is_corners = &e == face && static_cast<int>(i) == corners;
        if (is_corners && n < 3) {
          source.fail(source.record() + " has " + std::to_string(static_cast<int64_t>(n)) +
                      " corners (a face needs at least 3)");
        }
        if (n < 0) source.fail(source.record() + " " + prop.name + " has a negative count");
        for (int64_t k = 0; k < static_cast<int64_t>(n); ++k) {
          const double v = source.read(*prop.type, prop.name);
          if (!is_corners) continue;
          if (v < 0 || v >= nv) {
            source.fail(source.record() + " index " + std::to_string(static_cast<int64_t>(v)) +
                        " out of range " + range);
          }
          mesh.indices.push_back(static_cast<uint32_t>(v));
        }
        if (is_corners) {
          mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
          mesh.face_material.push_back(0);
        }
      }
      source.end_record();
      if (&e == vertex) mesh.positions.push_back(p);
    }
  }
  if (source.has_trailing_content()) source.fail("unexpected content after the last element");
  return mesh;
}

}  // namespace vsd::io
