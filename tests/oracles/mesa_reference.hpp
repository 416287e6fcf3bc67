// Reference rasterisation by Mesa's llvmpipe through OSMesa: pixel centres at half-integers, the
// top-left fill rule as vsd states it (row 0 at the top), clipping to the view volume, a 32-bit
// float depth buffer. llvmpipe snaps vertices to 1/256 pixel (8 sub-pixel bits), so a pixel centre
// within ~0.002 px of an edge may fall on the other side of it than exact arithmetic says.
//
// The geometry is uploaded once into a buffer object, as non-indexed triangles whose flat colour is
// the face id + 1 in RGBA bytes, so ids come back exactly. Rendering goes to a framebuffer object
// (RGBA8 colour, GL_DEPTH_COMPONENT32F depth) of the renderer's size.
//
// llvmpipe reads LP_NUM_THREADS when the first OSMesa context of the process is created: set it
// before constructing the first MesaRenderer.
#pragma once

#include <memory>
#include <string>

#include "core/triangle_scene.hpp"
#include "vsd/algorithm.hpp"
#include "vsd/camera.hpp"
#include "vsd/frame.hpp"

namespace vsd {

class MesaRenderer {
 public:
  // Throws vsd::Error if OSMesa cannot make a context, the renderer is not llvmpipe, or the size or
  // the scene is more than GL takes.
  MesaRenderer(const TriangleScene& scene, int width, int height);
  ~MesaRenderer();
  MesaRenderer(const MesaRenderer&) = delete;
  MesaRenderer& operator=(const MesaRenderer&) = delete;

  // set_view + draw + read. The view's size must be the renderer's.
  Frame render(const View& view, CullMode cull = CullMode::kNone);

  // The pieces of render(), so a benchmark can time draw + read alone.
  void set_view(const View& view, CullMode cull = CullMode::kNone);  // matrices, culling
  void draw();                                                       // clear, draw all, glFinish
  // Ids and view-axis depth of the last draw into `frame` (resized to the renderer's size), row 0
  // at the top.
  void read(Frame& frame);
  // The two glReadPixels of read() alone: the colour (id + 1, 0 for background) and window z
  // as GL gives them, bottom row first, without their conversion (what a benchmark times), into
  // width x height values each.
  void read_raw(uint32_t* ids, float* window_z);
  // Depth alone (colour writes masked off, as a depth pre-pass draws): read() then gives face -1
  // everywhere and background where the depth buffer is still clear, read_raw() leaves `ids`.
  void set_depth_only(bool on);

  int width() const;
  int height() const;
  const std::string& gl_renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsd
