#include "mesa_reference.hpp"

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "vsd/error.hpp"

namespace vsd {
namespace {

// One vertex of the non-indexed triangle stream: world position and id + 1 as RGBA bytes.
struct Vertex {
  float x, y, z;
  uint8_t rgba[4];
};
static_assert(sizeof(Vertex) == 16);

// The colour read back as a little-endian uint32 is the id + 1; 0 (the clear colour) is background.
static_assert(std::endian::native == std::endian::little);

}  // namespace

struct MesaRenderer::Impl {
  OSMesaContext context = nullptr;
  uint32_t default_buffer = 0;  // OSMesa needs one to make the context current; we draw to the FBO
  GLuint fbo = 0, color_rb = 0, depth_rb = 0, vbo = 0;
  GLsizei vertices = 0;
  int width = 0, height = 0;
  Camera camera;
  bool has_view = false, depth_only = false;
  std::string renderer;

  void make_current() {
    if (OSMesaGetCurrentContext() == context) return;
    if (!OSMesaMakeCurrent(context, &default_buffer, GL_UNSIGNED_BYTE, 1, 1)) {
      throw Error("OSMesa: cannot make the context current");
    }
  }
  ~Impl() {
    if (context == nullptr) return;
    if (OSMesaGetCurrentContext() != context) {
      OSMesaMakeCurrent(context, &default_buffer, GL_UNSIGNED_BYTE, 1, 1);
    }
    if (vbo != 0) glDeleteBuffers(1, &vbo);
    if (fbo != 0) glDeleteFramebuffers(1, &fbo);
    if (color_rb != 0) glDeleteRenderbuffers(1, &color_rb);
    if (depth_rb != 0) glDeleteRenderbuffers(1, &depth_rb);
    OSMesaDestroyContext(context);
  }
};

namespace {

void check_gl(const char* what) {
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char message[128];
    std::snprintf(message, sizeof message, "OpenGL: %s failed (error 0x%04x)", what, err);
    throw Error(message);
  }
}

}  // namespace

MesaRenderer::MesaRenderer(const TriangleScene& scene, int width, int height)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (width <= 0 || height <= 0) {
    throw Error("MesaRenderer: size must be positive (got " + std::to_string(width) + "x" +
                std::to_string(height) + ")");
  }
  m.width = width;
  m.height = height;
  // Depth lives in the FBO, so the default framebuffer needs none.
  m.context = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (m.context == nullptr) throw Error("OSMesa: cannot create a context");
  m.make_current();
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  m.renderer = name != nullptr ? name : "";
  if (m.renderer.find("llvmpipe") == std::string::npos) {
    throw Error("OSMesa renders with '" + m.renderer + "', not llvmpipe");
  }

  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width > max_size || height > max_size) {
    throw Error("MesaRenderer: " + std::to_string(width) + "x" + std::to_string(height) +
                " exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_size));
  }
  glGenFramebuffers(1, &m.fbo);
  glGenRenderbuffers(1, &m.color_rb);
  glGenRenderbuffers(1, &m.depth_rb);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glBindRenderbuffer(GL_RENDERBUFFER, m.color_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.color_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, m.depth_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth_rb);
  check_gl("creating the framebuffer");
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("OpenGL: the RGBA8 + DEPTH_COMPONENT32F framebuffer is incomplete");
  }
  GLint depth_type = 0, depth_bits = 0;
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                                        GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &depth_type);
  glGetFramebufferAttachmentParameteriv(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                                        GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depth_bits);
  if (depth_type != GL_FLOAT || depth_bits != 32) {
    throw Error("OpenGL: the depth buffer is not 32-bit float (" + std::to_string(depth_bits) +
                " bits)");
  }
  glDrawBuffer(GL_COLOR_ATTACHMENT0);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glViewport(0, 0, width, height);

  if (scene.triangles.size() > static_cast<size_t>(std::numeric_limits<GLsizei>::max() / 3)) {
    throw Error("MesaRenderer: too many triangles for one glDrawArrays (" +
                std::to_string(scene.triangles.size()) + ")");
  }
  std::vector<Vertex> stream;
  stream.reserve(scene.triangles.size() * 3);
  for (size_t t = 0; t < scene.triangles.size(); ++t) {
    const uint32_t code = static_cast<uint32_t>(scene.tri_face[t]) + 1u;
    const uint8_t rgba[4] = {static_cast<uint8_t>(code), static_cast<uint8_t>(code >> 8),
                             static_cast<uint8_t>(code >> 16), static_cast<uint8_t>(code >> 24)};
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = scene.flat.positions[scene.triangles[t][k]];
      stream.push_back({p.x, p.y, p.z, {rgba[0], rgba[1], rgba[2], rgba[3]}});
    }
  }
  m.vertices = static_cast<GLsizei>(stream.size());
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(stream.size() * sizeof(Vertex)),
               stream.data(), GL_STATIC_DRAW);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Vertex), nullptr);
  glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex),
                 reinterpret_cast<const void*>(offsetof(Vertex, rgba)));
  check_gl("uploading the triangles");

  // Ids must come back bit-exact: one colour per triangle, nothing that mixes or perturbs colours.
  glShadeModel(GL_FLAT);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_LIGHTING);
  glDisable(GL_MULTISAMPLE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthRange(0.0, 1.0);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1.0);
  glFrontFace(GL_CW);  // see set_view
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  check_gl("setting up state");
}

MesaRenderer::~MesaRenderer() = default;

int MesaRenderer::width() const { return impl_->width; }
int MesaRenderer::height() const { return impl_->height; }
const std::string& MesaRenderer::gl_renderer() const { return impl_->renderer; }

void MesaRenderer::set_view(const View& view, CullMode cull) {
  Impl& m = *impl_;
  validate(view);
  if (view.width != m.width || view.height != m.height) {
    throw Error("MesaRenderer: view is " + std::to_string(view.width) + "x" +
                std::to_string(view.height) + " but the renderer is " + std::to_string(m.width) +
                "x" + std::to_string(m.height));
  }
  m.make_current();
  const double aspect = static_cast<double>(view.width) / view.height;
  // llvmpipe applies the top-left rule with an FBO's row 0 on top, but GL puts window y = 0 (the
  // bottom of the picture) in row 0. Mirroring y in clip space puts vsd's row 0 in row 0, so
  // llvmpipe's top-left rule is vsd's and rows need no flip; the mirror reverses screen-space
  // winding, hence glFrontFace(GL_CW) for vsd's counter-clockwise front faces.
  const glm::dmat4 mirror_y = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, -1.0, 1.0));
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(glm::value_ptr(mirror_y * projection_matrix(view.camera, aspect)));
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(glm::value_ptr(view_matrix(view.camera)));
  if (cull == CullMode::kNone) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(cull == CullMode::kBack ? GL_BACK : GL_FRONT);
  }
  check_gl("setting the view");
  m.camera = view.camera;
  m.has_view = true;
}

void MesaRenderer::draw() {
  Impl& m = *impl_;
  if (!m.has_view) throw Error("MesaRenderer: draw() before set_view()");
  m.make_current();
  glClear(m.depth_only ? GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (m.vertices > 0) glDrawArrays(GL_TRIANGLES, 0, m.vertices);
  glFinish();
}

void MesaRenderer::read(Frame& frame) {
  Impl& m = *impl_;
  const size_t w = static_cast<size_t>(m.width), h = static_cast<size_t>(m.height);
  frame.width = m.width;
  frame.height = m.height;
  frame.face.resize(w * h);
  frame.depth.resize(w * h);
  frame.color.clear();
  read_raw(reinterpret_cast<uint32_t*>(frame.face.data()), frame.depth.data());

  // Window z back to view-axis depth (glm's OpenGL-style matrices, glDepthRange(0, 1)).
  const double n = m.camera.near, f = m.camera.far;
  const bool perspective = m.camera.projection == Projection::kPerspective;
  for (size_t i = 0; i < w * h; ++i) {
    const int32_t code = m.depth_only ? (frame.depth[i] < 1.0f ? 1 : 0) : frame.face[i];
    if (code == 0) {
      frame.face[i] = -1;
      frame.depth[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    frame.face[i] = m.depth_only ? -1 : code - 1;
    const double z = frame.depth[i];
    frame.depth[i] = static_cast<float>(perspective ? n * f / (f - z * (f - n)) : n + z * (f - n));
  }
  frame.stats = Stats{};
}

void MesaRenderer::read_raw(uint32_t* ids, float* window_z) {
  Impl& m = *impl_;
  m.make_current();
  if (!m.depth_only) glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, ids);
  glReadPixels(0, 0, m.width, m.height, GL_DEPTH_COMPONENT, GL_FLOAT, window_z);
  check_gl("reading back");
}

void MesaRenderer::set_depth_only(bool on) {
  Impl& m = *impl_;
  m.make_current();
  m.depth_only = on;
  const GLboolean write = on ? GL_FALSE : GL_TRUE;
  glColorMask(write, write, write, write);
  check_gl("setting the colour mask");
}

Frame MesaRenderer::render(const View& view, CullMode cull) {
  set_view(view, cull);
  draw();
  Frame frame;
  read(frame);
  return frame;
}

}  // namespace vsd
