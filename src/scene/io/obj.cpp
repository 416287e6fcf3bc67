// A strict Wavefront OBJ reader: polygons ('f') kept whole and in file order, 'usemtl' runs mapped
// to materials from the 'mtllib' files (Kd as base colour, d or Tr as opacity). Texture and normal
// indices are checked but not kept. Free-form geometry, points and lines are rejected rather than
// dropped. Every error names the file, the line and the element.
#include <algorithm>
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "scene/io/loaders.hpp"
#include "scene/io/text.hpp"

namespace vsd::io {

namespace {

// Statements that only steer display or grouping: nothing to keep.
bool is_ignored_statement(std::string_view s) {
  for (std::string_view k : {"vp", "o", "g", "s", "mg", "usemap", "maplib", "lod", "shadow_obj",
                             "trace_obj", "bevel", "c_interp", "d_interp"}) {
    if (s == k) return true;
  }
  return false;
}

bool is_free_form_statement(std::string_view s) {
  for (std::string_view k : {"cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm",
                             "trim", "hole", "scrv", "sp", "end", "con"}) {
    if (s == k) return true;
  }
  return false;
}

// MTL statements we read past: colours, maps and options we do not use (Wavefront's MTL and the
// common PBR extension). Anything else is an error, so a file that is not MTL is not taken as one.
bool is_ignored_mtl_statement(std::string_view s) {
  for (std::string_view k :
       {"Ka",    "Ks",   "Ke",   "Ns", "Ni", "Tf", "illum", "sharpness", "bump",  "disp",
        "decal", "refl", "norm", "Pr", "Pm", "Ps", "Pc",    "Pcr",       "aniso", "anisor"}) {
    if (s == k) return true;
  }
  return s.starts_with("map_");
}

}  // namespace

void read_mtl(const std::string& path, std::string_view text,
              std::unordered_map<std::string, Material>& out) {
  LineReader lines(text);
  std::string_view line, token;
  Material* current = nullptr;
  bool has_d = false;
  auto fail = [&](const std::string& reason) { fail_at(path, lines.number(), reason); };
  auto number = [&](Tokens& tokens, const char* what) {
    float v = 0;
    if (!tokens.next(token)) fail(std::string(what) + " needs a number");
    if (!parse_float(token, v) || !std::isfinite(v)) {
      fail(std::string(what) + ": " + quote(token) + " is not a finite number");
    }
    return v;
  };
  while (lines.next_content(line)) {
    Tokens tokens(line);
    tokens.next(token);
    if (token == "newmtl") {
      const std::string name(tokens.rest());
      if (name.empty()) fail("newmtl needs a name");
      current = &out[name];
      *current = Material{};
      current->name = name;
      has_d = false;
      continue;
    }
    if (is_ignored_mtl_statement(token)) continue;
    if (token != "Kd" && token != "d" && token != "Tr") fail("unknown statement " + quote(token));
    if (!current) fail(std::string(token) + " before the first newmtl");
    if (token == "Kd") {
      const float r = number(tokens, "Kd");
      current->base_color = glm::vec3(r);
      if (!tokens.rest().empty()) {
        current->base_color.g = number(tokens, "Kd");
        current->base_color.b = number(tokens, "Kd");
      }
    } else if (token == "d") {
      if (tokens.rest().starts_with("-halo")) tokens.next(token);
      current->opacity = number(tokens, "d");
      has_d = true;
    } else {
      const float transparency = number(tokens, "Tr");
      if (!has_d) current->opacity = 1.0f - transparency;
    }
    if (!tokens.rest().empty()) fail("unexpected " + quote(tokens.rest()));
    if (current->opacity < 0.0f || current->opacity > 1.0f) fail("opacity must be in [0, 1]");
    const glm::vec3& c = current->base_color;
    if (!(c.r >= 0 && c.r <= 1 && c.g >= 0 && c.g <= 1 && c.b >= 0 && c.b <= 1)) {
      fail("Kd must be in [0, 1], as in a scene JSON's base_color");
    }
  }
}

namespace {

// Positive OBJ indices may point forward, so each kind (vertex, texture, normal) keeps only its
// largest index and where it was, to be checked at the end.
struct LargestIndex {
  int64_t index = 0;  // 1-based, as written
  size_t line = 0, face = 0;
};

constexpr const char* kIndexKind[3] = {"", "texture ", "normal "};

}  // namespace

Mesh read_obj(const std::string& path, std::string_view text, std::vector<Material>& materials,
              const FileAccess& files) {
  LineReader lines(text);
  std::string_view raw, token;
  std::string joined;  // a statement continued over lines with '\'
  auto fail = [&](const std::string& reason) { fail_at(path, lines.number(), reason); };

  Mesh mesh;
  mesh.name = path;
  mesh.positions.reserve(text.size() / 32);
  size_t counts[3] = {0, 0, 0};  // v, vt and vn statements so far
  LargestIndex largest[3];
  // Materials by first use: slot 0 is the scene's default material, slot k > 0 is used_names[k-1].
  std::vector<std::string> used_names;
  std::unordered_map<std::string, uint32_t> slot_of;
  uint32_t slot = 0;
  std::unordered_map<std::string, Material> library;

  // One corner index of `kind` (0 vertex, 1 texture, 2 normal) as written, 0-based.
  auto resolve = [&](std::string_view t, int kind) -> uint32_t {
    int64_t i = 0;
    const int64_t count = static_cast<int64_t>(counts[kind]);
    auto face = [&] { return "face " + std::to_string(mesh.face_count()) + ": "; };
    if (!parse_int(t, i)) {
      fail(face() + quote(t) + " is not an integer " + kIndexKind[kind] + "index");
    }
    if (i == 0) fail(face() + kIndexKind[kind] + "index 0 is not valid (OBJ counts from 1)");
    if (i < 0) {
      if (i < -count) {  // not -i > count: -INT64_MIN overflows
        fail(face() + "relative " + kIndexKind[kind] + "index " + std::to_string(i) +
             " reaches before the first one (" + std::to_string(count) + " so far)");
      }
      return static_cast<uint32_t>(count + i);
    }
    if (i > largest[kind].index) largest[kind] = {i, lines.number(), mesh.face_count()};
    return static_cast<uint32_t>(std::min<int64_t>(i - 1, UINT32_MAX));
  };

  while (lines.next_raw(raw)) {
    std::string_view line = trim(raw);
    if (line.ends_with('\\')) {
      joined.assign(line.substr(0, line.size() - 1));
      while (lines.next_raw(raw)) {
        line = trim(raw);
        const bool more = line.ends_with('\\');
        joined += ' ';
        joined += more ? line.substr(0, line.size() - 1) : line;
        if (!more) break;
      }
      line = joined;
    }
    line = trim(LineReader::strip_comment(line));
    if (line.empty()) continue;
    Tokens tokens(line);
    tokens.next(token);
    const std::string_view keyword = token;

    if (keyword == "v") {
      glm::vec3 p;
      auto vertex = [&] { return "vertex " + std::to_string(mesh.positions.size() + 1); };
      for (int k = 0; k < 3; ++k) {
        if (!tokens.next(token)) {
          fail(vertex() + " has " + std::to_string(k) + " coordinates (needs 3)");
        }
        if (!parse_float(token, p[k])) fail(vertex() + ": " + quote(token) + " is not a number");
        if (!std::isfinite(p[k])) {
          fail(vertex() + " " + non_finite_coordinate(token));
        }
      }
      // Optional w, or a vertex colour r g b (a common extension), or both.
      int extra = 0;
      float ignored = 0;
      for (; tokens.next(token); ++extra) {
        if (!parse_float(token, ignored)) fail(vertex() + ": " + quote(token) + " is not a number");
      }
      if (extra == 2 || extra > 4) fail(vertex() + " has " + std::to_string(3 + extra) + " values");
      mesh.positions.push_back(p);
      ++counts[0];
    } else if (keyword == "vt" || keyword == "vn") {
      int values = 0;
      float ignored = 0;
      for (; tokens.next(token); ++values) {
        if (!parse_float(token, ignored)) {
          fail(std::string(keyword) + ": " + quote(token) + " is not a number");
        }
      }
      if (keyword == "vt" ? values < 1 || values > 3 : values != 3) {
        fail(std::string(keyword) + " has " + std::to_string(values) + " values (needs " +
             (keyword == "vt" ? "1 to 3)" : "3)"));
      }
      ++counts[keyword == "vt" ? 1 : 2];
    } else if (keyword == "f" || keyword == "fo") {
      size_t corners = 0;
      for (; tokens.next(token); ++corners) {
        // v, v/t, v/t/n or v//n
        const size_t s1 = token.find('/');
        const size_t s2 = s1 == token.npos ? token.npos : token.find('/', s1 + 1);
        if (s2 != token.npos && token.find('/', s2 + 1) != token.npos) {
          fail("face " + std::to_string(mesh.face_count()) + ": " + quote(token) +
               " is not a corner (v, v/t, v/t/n or v//n)");
        }
        mesh.indices.push_back(resolve(token.substr(0, s1), 0));
        if (s1 == token.npos) continue;
        const std::string_view t =
            token.substr(s1 + 1, s2 == token.npos ? token.npos : s2 - s1 - 1);
        if (!t.empty() || s2 == token.npos) resolve(t, 1);
        if (s2 != token.npos) resolve(token.substr(s2 + 1), 2);
      }
      if (corners < 3) {
        fail("face " + std::to_string(mesh.face_count()) + " has " + std::to_string(corners) +
             " corners (a face needs at least 3)");
      }
      mesh.face_offsets.push_back(static_cast<uint32_t>(mesh.indices.size()));
      mesh.face_material.push_back(slot);
    } else if (keyword == "usemtl") {
      const std::string name(tokens.rest());
      if (name.empty()) fail("usemtl needs a material name");
      const auto [it, inserted] = slot_of.try_emplace(name, used_names.size() + 1);
      if (inserted) used_names.push_back(name);
      slot = it->second;
    } else if (keyword == "mtllib") {
      // Usually one file; a name with blanks is tried whole before splitting it. Each must lie
      // where the load may read.
      const std::string where = path + ":" + std::to_string(lines.number()) + ": mtllib";
      const std::string whole(tokens.rest());
      std::vector<std::string> names{whole};
      std::error_code ec;
      if (!std::filesystem::exists(std::filesystem::path(path).parent_path() / whole, ec)) {
        names.clear();
        while (tokens.next(token)) names.emplace_back(token);
      }
      // A missing library is not an error: its materials fall back to the default colours.
      for (const std::string& name : names) {
        const std::string file = files.resolve(path, name, where);
        if (std::filesystem::exists(file, ec)) read_mtl(file, files.read(file), library);
      }
    } else if (keyword == "l" || keyword == "p") {
      fail(std::string(keyword == "l" ? "lines ('l')" : "points ('p')") +
           " are not supported (only polygons, 'f')");
    } else if (is_free_form_statement(keyword)) {
      fail("free-form geometry (" + quote(keyword) + ") is not supported");
    } else if (!is_ignored_statement(keyword)) {
      fail("unknown statement " + quote(keyword));
    }
  }

  for (int kind = 0; kind < 3; ++kind) {
    const LargestIndex& l = largest[kind];
    if (l.index > static_cast<int64_t>(counts[kind])) {
      fail_at(path, l.line,
              "face " + std::to_string(l.face) + " " + kIndexKind[kind] + "index " +
                  std::to_string(l.index) + " out of range " +
                  (counts[kind] == 0 ? std::string("(there are none)")
                                     : "(1.." + std::to_string(counts[kind]) + ")"));
    }
  }

  const uint32_t base = static_cast<uint32_t>(materials.size());
  for (const std::string& name : used_names) {
    const auto it = library.find(name);
    Material fallback;
    fallback.name = name;
    materials.push_back(it != library.end() ? it->second : fallback);
  }
  for (uint32_t& m : mesh.face_material) m = m == 0 ? 0 : base + m - 1;
  return mesh;
}

}  // namespace vsd::io
