// A strict OFF reader (Geomview's Object File Format, as CGAL writes it). One vertex or face per
// line; '#' starts a comment. Headers [ST][C][N]OFF are accepted and the per-vertex texture
// coordinates, colours and normals they announce are skipped; per-face colours are skipped too.
// Polygons stay whole and in file order. Every error names the file, the line and the element.
#include <algorithm>
#include <string>

#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"

namespace vsd::io {

namespace {

// True if `header` is [ST][C][N]OFF; `extras` says whether vertex lines carry more than x y z.
bool parse_header(std::string_view header, bool& extras, bool& higher_dimension) {
  std::string_view h = header;
  for (std::string_view prefix : {"ST", "C", "N"}) {
    if (h.starts_with(prefix)) h.remove_prefix(prefix.size());
  }
  extras = h.size() != header.size();
  higher_dimension = h == "4OFF" || h == "nOFF" || h == "4nOFF";
  return h == "OFF";
}

// The next token of a count line as a non-negative count that fits in 32 bits.
bool parse_count(Tokens& tokens, uint32_t& count) {
  std::string_view t;
  int64_t v = 0;
  if (!tokens.next(t) || !parse_int(t, v) || v < 0 || v > int64_t{UINT32_MAX}) return false;
  count = static_cast<uint32_t>(v);
  return true;
}

}  // namespace

Mesh read_off(const std::string& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line, token;
  auto fail = [&](const std::string& reason) { fail_at(path, lines.number(), reason); };

  if (!lines.next_content(line)) {
    fail_at(path, std::max<size_t>(lines.number(), 1), "not an OFF file (no header)");
  }
  Tokens header(line);
  header.next(token);
  bool extras = false, higher_dimension = false;
  if (!parse_header(token, extras, higher_dimension)) {
    if (higher_dimension) fail(quote(token) + " (4-D or n-D OFF) is not supported");
    fail("not an OFF file (header " + quote(token) + ")");
  }
  // The counts may follow the keyword on the same line.
  Tokens counts(header.rest());
  if (counts.rest() == "BINARY") fail("binary OFF is not supported");
  if (counts.rest().empty()) {
    if (!lines.next_content(line)) {
      fail("unexpected end of file: expected the vertex and face counts");
    }
    counts = Tokens(line);
  }
  uint32_t nv = 0, nf = 0, ne = 0;
  if (!parse_count(counts, nv) || !parse_count(counts, nf) ||
      (!counts.rest().empty() && !parse_count(counts, ne)) || !counts.rest().empty()) {
    fail("expected the counts 'vertices faces [edges]', got " + quote(line));
  }

  Mesh mesh;
  mesh.name = path;
  // Every vertex line takes at least 6 bytes and every face line 8, so a lying header cannot make
  // us reserve more than the file could hold.
  mesh.positions.reserve(std::min<size_t>(nv, text.size() / 6));
  mesh.face_offsets.reserve(std::min<size_t>(nf, text.size() / 8) + 1);
  mesh.indices.reserve(std::min<size_t>(size_t{nf} * 3, text.size() / 2));

  for (uint32_t v = 0; v < nv; ++v) {
    if (!lines.next_content(line)) {
      fail("unexpected end of file: expected " + std::to_string(nv) + " vertices, found " +
           std::to_string(v));
    }
    Tokens tokens(line);
    glm::vec3 p;
    for (int k = 0; k < 3; ++k) {
      if (!tokens.next(token)) {
        fail("vertex " + std::to_string(v) + " has " + std::to_string(k) +
             " coordinates (needs 3)");
      }
      if (!parse_float(token, p[k])) {
        fail("vertex " + std::to_string(v) + ": " + quote(token) + " is not a number");
      }
      if (!std::isfinite(p[k])) {
        fail("vertex " + std::to_string(v) + " " + non_finite_coordinate(token));
      }
    }
    if (!extras && !tokens.rest().empty()) {
      fail("vertex " + std::to_string(v) + " has more than 3 coordinates (" + quote(tokens.rest()) +
           " left over; the header 'OFF' announces no colours or normals)");
    }
    float ignored = 0;
    while (tokens.next(token)) {
      if (!parse_float(token, ignored)) {
        fail("vertex " + std::to_string(v) + ": " + quote(token) + " is not a number");
      }
    }
    mesh.positions.push_back(p);
  }

  const std::string range =
      nv == 0 ? "(there are no vertices)" : "(0.." + std::to_string(nv - 1) + ")";
  for (uint32_t f = 0; f < nf; ++f) {
    if (!lines.next_content(line)) {
      fail("unexpected end of file: expected " + std::to_string(nf) + " faces, found " +
           std::to_string(f));
    }
    Tokens tokens(line);
    int64_t n = 0, index = 0;
    tokens.next(token);
    if (!parse_int(token, n)) {
      fail("face " + std::to_string(f) + ": " + quote(token) + " is not a corner count");
    }
    if (n < 3) {
      fail("face " + std::to_string(f) + " has " + std::to_string(n) +
           " corners (a face needs at least 3)");
    }
    for (int64_t k = 0; k < n; ++k) {
      if (!tokens.next(token)) {
        fail("face " + std::to_string(f) + " has " + std::to_string(k) + " of its " +
             std::to_string(n) + " corner indices");
      }
      if (!parse_int(token, index)) {
        fail("face " + std::to_string(f) + ": " + quote(token) + " is not a vertex index");
      }
      if (index < 0 || index >= int64_t{nv}) {
        fail("face " + std::to_string(f) + " index " + std::to_string(index) + " out of range " +
             range);
      }
      mesh.indices.push_back(static_cast<uint32_t>(index));
    }
    // An optional colour: a colour-map index, RGB or RGBA.
    int colour_values = 0;
    float ignored = 0;
    while (tokens.next(token)) {
      if (!parse_float(token, ignored)) {
        fail("face " + std::to_string(f) + ": " + quote(token) + " is not a number");
      }
      ++colour_values;
    }
    if (colour_values == 2 || colour_values > 4) {
      fail("face " + std::to_string(f) + " has " + std::to_string(colour_values) +
           " values after its " + std::to_string(n) +
           " corner indices (a face colour has 1, 3 or 4)");
    }
    mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
  }
  mesh.face_material.assign(nf, 0);

  if (lines.next_content(line)) {
    fail("unexpected content after the last face (the header declares " + std::to_string(nv) +
         " vertices and " + std::to_string(nf) + " faces): " + quote(line));
  }
  return mesh;
}

}  // namespace vsd::io
