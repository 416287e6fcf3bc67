// A strict STL reader, binary and ASCII. Each triangle keeps its own three vertices (no joining)
// and the file's order; the facet normals are read and ignored (the corner order says which side
// is the front). A binary STL is an 80-byte header, a little-endian uint32 count n and n records
// of 50 bytes (normal, three corners as 12 floats, a 16-bit attribute), so its size must be
// exactly 84 + 50 n. An ASCII STL is, one statement per line:
//   solid [name] / facet normal x y z / outer loop / vertex x y z (three times) / endloop /
//   endfacet ... / endsolid [name]
// and several solids may follow each other. Anything else — a fourth vertex, a missing keyword,
// a truncated file, text after the last solid — is an error naming the line.
#include <cctype>
#include <cmath>
#include <cstring>

#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"

namespace vsd::io {

namespace {

constexpr size_t kBinaryHeader = 84;
constexpr size_t kBinaryRecord = 50;

bool equals_nocase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  }
  return true;
}

// The first keyword of a line, for "solid" sniffing and the grammar (keywords are case-blind:
// some exporters write them in capitals).
bool starts_with_keyword(std::string_view line, std::string_view keyword) {
  Tokens tokens(line);
  std::string_view first;
  return tokens.next(first) && equals_nocase(first, keyword);
}

void add_triangle(Mesh& mesh, const glm::vec3 (&corners)[3]) {
  for (const glm::vec3& p : corners) {
    mesh.indices.push_back(static_cast<uint32_t>(mesh.positions.size()));
    mesh.positions.push_back(p);
  }
  mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
  mesh.face_material.push_back(0);
}

Mesh read_binary(const std::string& path, std::string_view bytes, uint32_t count) {
  Mesh mesh;
  mesh.name = path;
  // The size was checked against the count: these reservations are bounded by the file.
  mesh.positions.reserve(size_t{count} * 3);
  mesh.indices.reserve(size_t{count} * 3);
  mesh.face_offsets.reserve(size_t{count} + 1);
  mesh.face_material.reserve(count);
  for (uint32_t f = 0; f < count; ++f) {
    const char* record = bytes.data() + kBinaryHeader + size_t{f} * kBinaryRecord;
    float v[9];
    std::memcpy(v, record + 12, sizeof v);  // after the normal; STL is little-endian, as we are
    for (float x : v) {
      if (!std::isfinite(x)) {
        throw Error(path + ": triangle " + std::to_string(f) + " has a non-finite coordinate (" +
                    std::to_string(x) + ") (at byte " +
                    std::to_string(kBinaryHeader + size_t{f} * kBinaryRecord) + ")");
      }
    }
    add_triangle(mesh, {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}});
  }
  return mesh;
}

Mesh read_ascii(const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line;
  auto fail = [&](const std::string& reason) { fail_at(path, lines.number(), reason); };
  // The next non-blank line into `line`, its first word into `keyword`, the rest into the
  // result; false at the end of the file.
  std::string_view keyword;
  auto next = [&](Tokens& rest) {
    do {
      if (!lines.next_raw(line)) return false;
      line = trim(line);
    } while (line.empty());
    Tokens tokens(line);
    tokens.next(keyword);
    rest = Tokens(tokens.rest());
    return true;
  };
  // The next statement must be `word`, in `context`.
  auto expect = [&](std::string_view word, const std::string& context) {
    Tokens rest("");
    if (!next(rest)) {
      fail("unexpected end of file " + context + " (expected '" + std::string(word) + "')");
    }
    if (!equals_nocase(keyword, word)) {
      fail("expected '" + std::string(word) + "' " + context + ", got " + quote(line));
    }
    return rest;
  };
  auto numbers = [&](Tokens tokens, float(&v)[3], const std::string& what, bool finite) {
    std::string_view token;
    for (float& x : v) {
      if (!tokens.next(token)) fail(what + " has fewer than 3 numbers");
      if (!parse_float(token, x)) fail(what + ": " + quote(token) + " is not a number");
      if (finite && !std::isfinite(x)) {
        fail(what + " " + non_finite_coordinate(token));
      }
    }
    if (!tokens.rest().empty()) fail(what + " has more than 3 numbers: " + quote(tokens.rest()));
  };
  auto nothing_after = [&](const Tokens& rest) {
    if (!rest.rest().empty()) {
      fail("unexpected " + quote(rest.rest()) + " after '" + std::string(keyword) + "'");
    }
  };

  Mesh mesh;
  mesh.name = path;
  Tokens rest("");
  // Solids, one after the other; the caller saw that the first non-blank line starts with "solid".
  while (next(rest)) {
    if (!equals_nocase(keyword, "solid")) {
      fail("expected 'solid' or the end of the file, got " + quote(line));
    }
    while (true) {
      if (!next(rest)) fail("unexpected end of file in a solid (expected 'endsolid')");
      if (equals_nocase(keyword, "endsolid")) break;
      const std::string facet = "facet " + std::to_string(mesh.face_count());
      if (!equals_nocase(keyword, "facet")) {
        fail("expected 'facet' or 'endsolid', got " + quote(line));
      }
      std::string_view word;
      if (!rest.next(word) || !equals_nocase(word, "normal")) {
        fail(facet + ": expected 'facet normal x y z', got " + quote(line));
      }
      float v[3][3];
      numbers(Tokens(rest.rest()), v[0], facet + " normal", false);  // read, not used
      if (!equals_nocase(expect("outer", "in " + facet).rest(), "loop")) {
        fail(facet + ": expected 'outer loop', got " + quote(line));
      }
      for (int k = 0; k < 3; ++k) {
        numbers(expect("vertex",
                       "in " + facet + " (after " + std::to_string(k) + " of its 3 vertices)"),
                v[k], facet + " vertex " + std::to_string(k), true);
      }
      if (!next(rest)) fail("unexpected end of file in " + facet + " (expected 'endloop')");
      if (equals_nocase(keyword, "vertex")) {
        fail(facet + " has more than 3 vertices (STL facets are triangles)");
      }
      if (!equals_nocase(keyword, "endloop")) {
        fail("expected 'endloop' after the 3 vertices of " + facet + ", got " + quote(line));
      }
      nothing_after(rest);
      nothing_after(expect("endfacet", "after the loop of " + facet));
      add_triangle(
          mesh,
          {{v[0][0], v[0][1], v[0][2]}, {v[1][0], v[1][1], v[1][2]}, {v[2][0], v[2][1], v[2][2]}});
    }
  }
  return mesh;
}

}  // namespace

Mesh read_stl(const std::string& path, std::string_view bytes) {
  // Binary if the size agrees with the count: some binary files' headers begin with "solid".
  uint32_t count = 0;
  const uint64_t binary_size = [&] {
    if (bytes.size() < kBinaryHeader) return uint64_t{0};
    std::memcpy(&count, bytes.data() + 80, sizeof count);
    return kBinaryHeader + uint64_t{count} * kBinaryRecord;
  }();
  if (bytes.size() == binary_size) {
    if (uint64_t{count} * 3 > UINT32_MAX) {
      throw Error(path + ": " + std::to_string(count) + " triangles are too many (at most " +
                  std::to_string(UINT32_MAX / 3) + ")");
    }
    return read_binary(path, bytes, count);
  }
  const std::string_view first = first_line(bytes);
  const bool solid = starts_with_keyword(first, "solid");
  const bool text = std::memchr(bytes.data(), 0, bytes.size()) == nullptr;
  if (solid && text) return read_ascii(path, bytes);
  const std::string binary = binary_size == 0
                                 ? "a binary STL has at least 84 bytes"
                                 : "a binary STL of " + std::to_string(count) +
                                       " triangles (the count at byte 80) has 84 + 50 * " +
                                       std::to_string(count) + " = " + std::to_string(binary_size) +
                                       " bytes, not " + std::to_string(bytes.size());
  if (solid) throw Error(path + ": binary (it has NUL bytes) but its size is wrong: " + binary);
  throw Error(path + ": not an STL file (it starts with " + quote(first) +
              "): an ASCII STL starts with 'solid', and " + binary);
}

}  // namespace vsd::io
