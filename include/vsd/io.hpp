// Loading scenes; writing frames (PNG, NPY, statistics JSON).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/export.hpp"
#include "vsd/frame.hpp"
#include "vsd/scene.hpp"
#include "vsd/shade.hpp"

namespace vsd {

// What a load may read (docs/limits.md). Only regular files are read: a FIFO, a device or a
// directory is refused. Files a scene refers to (an OBJ's mtllib, a glTF's buffers, a scene
// JSON's meshes) must lie, symbolic links resolved, inside the folder of the file named to
// load_scene or inside one of `allowed_folders` ("/" allows every path). The defaults suit a
// service that loads files sent by others.
struct LoadOptions {
  std::vector<std::string> allowed_folders;
  // Largest file read (the one named or one it refers to), in bytes.
  uint64_t max_file_bytes = uint64_t{4} << 30;
  // Most faces a scene may have, every object's counted (a small scene JSON can place a large
  // mesh many times); about 10 GB to render at the default.
  uint64_t max_faces = 100'000'000;
};

// Loads a mesh file (.obj, .off, .ply, .stl, .gltf, .glb) as a one-object scene, or a scene JSON
// (.json, see docs/scene-format.md). Face order and polygons stay as the file has them. Throws
// vsd::Error naming the file, the element (line, face, vertex) and the reason.
VSD_API Scene load_scene(const std::string& path, const LoadOptions& options = {});

// Loads one mesh file (no scene JSON). Materials the file declares are appended to `materials`.
VSD_API Mesh load_mesh(const std::string& path, std::vector<Material>& materials,
                       const LoadOptions& options = {});

// Checks a scene after construction: finite coordinates, indices in range, faces with >= 3 corners,
// material indices in range. Throws vsd::Error naming the element.
VSD_API void validate(const Scene& scene);

// The built-in default scene: interpenetrating and overlapping objects, a visibility cycle and, if
// the CGAL meshes are installed (see `make deps`), a real mesh.
VSD_API Scene default_scene();

// Writers: PNG (8-bit sRGB), NPY (ids <i4 (H, W); depth <f4 (H, W)), statistics JSON. Every
// writer replaces the file, or writes to standard output when the path is "-", and checks every
// write: a full disk is a vsd::Error("<path>: cannot write: No space left on device"). A file left
// unfinished (an error, or a row writer destroyed before finish()) is removed again, unless it is
// standard output or a device.
//
// RGB unless some pixel is translucent (smaller files, the same picture). Any size PNG holds: up
// to 2^31 - 1 pixels each way.
VSD_API void write_png(const std::string& path, const Frame& frame);
// Any text (JSON a caller made), written and checked as the writers above write theirs.
// Any text (JSON a caller made), written and checked as the writers above write theirs.
VSD_API void write_text_file(const std::string& path, std::string_view text);
VSD_API void write_ids_npy(const std::string& path, const Frame& frame);
VSD_API void write_depth_npy(const std::string& path, const Frame& frame);

// Row writers: the file is opened (and its header written) when the writer is made, so a bad path
// fails before a long render, and each row is written as it comes, top to bottom, so a picture of
// any height takes memory for one row. finish() checks that every row came and closes the file;
// a writer destroyed before finish() removes its file (see above). Errors are vsd::Error as above.

// An 8-bit sRGB PNG, RGB or (`alpha`) RGBA, encoded by libpng.
class VSD_API PngWriter {
 public:
  PngWriter(const std::string& path, int width, int height, bool alpha = false);
  ~PngWriter();
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  void write_row(std::span<const Rgba8> row);  // width pixels
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A NumPy .npy array of shape (height, width): face ids (<i4) or depth (<f4), as write_ids_npy
// and write_depth_npy write a whole frame.
class VSD_API NpyWriter {
 public:
  enum class Type { kInt32, kFloat32 };
  NpyWriter(const std::string& path, int width, int height, Type type);
  ~NpyWriter();
  NpyWriter(const NpyWriter&) = delete;
  NpyWriter& operator=(const NpyWriter&) = delete;

  void write_row(std::span<const int32_t> row);  // Type::kInt32: width ids
  void write_row(std::span<const float> row);    // Type::kFloat32: width depths
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
VSD_API void write_stats_json(const std::string& path, const Frame& frame,
                              const std::string& algorithm);

// SVG of the frame's vector output (Frame::polygons, in drawing order), coloured with `colors`
// (vsd::flat_colors of the scene and view, as the PNG's flat shading): one path per run of
// consecutive polygons of a face, with its face id as the attribute data-face.
VSD_API void write_svg(const std::string& path, const Frame& frame, const FlatColors& colors);

// JSON of what each face of the frame's vector output shows: its exactly visible region as
// disjoint convex polygons in pixel coordinates (the parts of its entries no later entry of
// Frame::polygons covers), its projected and visible areas in pixels and their ratio:
// {"width", "height", "faces": [{"face", "projected_area", "visible_area", "visible_share",
// "polygons": [[[x, y], ...], ...]}, ...]} by face id, for every face the list has.
VSD_API void write_visible_polygons_json(const std::string& path, const Frame& frame);

}  // namespace vsd
