// PNG through libpng, row by row: stb_image_write (used before) encodes only a whole image held
// in memory, in int-indexed buffers that overflow past 2^30 bytes of rows.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "output/write_file.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

struct PngWriter::Impl {
  RowFile out;
  bool alpha;
  png_structp png = nullptr;
  png_infop info = nullptr;
  // What went wrong inside libpng, kept by its callbacks (which must not throw): a failed write's
  // errno, else libpng's own message.
  int write_errno = 0;
  char message[256] = "";
  bool failed = false;
  std::vector<png_byte> row;  // one row as libpng takes it: RGB or RGBA bytes

  Impl(const std::string& path, int w, int h, bool a) : out(path, w, h), alpha(a) {}
  ~Impl() { png_destroy_write_struct(&png, &info); }

  // Runs one step of libpng, which reports errors by longjmp to the setjmp below. The step is a
  // captureless function and the callbacks hold no C++ objects, so the jump skips no destructor
  // and no exception ever crosses libpng's C frames: the error is thrown here, after the jump.
  void run(void (*step)(Impl&)) {
    // After an error libpng's state is undefined: it is not called again.
    if (failed) throw Error(out.file.error("an earlier write failed"));
    if (!guarded(*this, step)) {
      failed = true;
      throw Error(out.file.error(write_errno != 0 ? std::strerror(write_errno) : message));
    }
  }
  static bool guarded(Impl& impl, void (*step)(Impl&)) {
    if (setjmp(png_jmpbuf(impl.png)) != 0) return false;
    step(impl);
    return true;
  }

  static void on_error(png_structp png, png_const_charp text) {
    auto* impl = static_cast<Impl*>(png_get_error_ptr(png));
    std::snprintf(impl->message, sizeof impl->message, "%s", text);
    png_longjmp(png, 1);
  }
  static void on_warning(png_structp, png_const_charp) {}
  static void on_write(png_structp png, png_bytep data, size_t size) {
    auto* impl = static_cast<Impl*>(png_get_io_ptr(png));
    impl->write_errno = impl->out.file.try_write(data, size);
    if (impl->write_errno != 0) png_error(png, "write failed");
  }
  // libpng's default flush would fflush its io pointer as a FILE*; OutputFile::close flushes.
  static void on_flush(png_structp) {}
};

PngWriter::PngWriter(const std::string& path, int width, int height, bool alpha) {
  if (width <= 0 || height <= 0) {
    throw Error(path + ": cannot write a " + std::to_string(width) + "×" + std::to_string(height) +
                " PNG: it needs at least one pixel");
  }
  impl_ = std::make_unique<Impl>(path, width, height, alpha);
  Impl& m = *impl_;
  m.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &m, Impl::on_error, Impl::on_warning);
  if (m.png != nullptr) m.info = png_create_info_struct(m.png);
  if (m.info == nullptr) throw Error(m.out.file.error("libpng could not start (out of memory)"));
  m.row.resize(static_cast<size_t>(width) * (alpha ? 4 : 3));
  m.run([](Impl& i) {
    png_set_write_fn(i.png, &i, Impl::on_write, Impl::on_flush);
    // libpng refuses pictures over a million pixels wide or high unless told otherwise; the
    // format itself holds 2^31 - 1.
    png_set_user_limits(i.png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
    png_set_IHDR(i.png, i.info, static_cast<png_uint_32>(i.out.width),
                 static_cast<png_uint_32>(i.out.height), 8,
                 i.alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(i.png, i.info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(i.png, i.info);
  });
}

PngWriter::~PngWriter() = default;

void PngWriter::write_row(std::span<const Rgba8> row) {
  Impl& m = *impl_;
  m.out.add_row(row.size());
  png_byte* dst = m.row.data();
  for (const Rgba8& c : row) {
    *dst++ = c.r, *dst++ = c.g, *dst++ = c.b;
    if (m.alpha) *dst++ = c.a;
  }
  m.run([](Impl& i) { png_write_row(i.png, i.row.data()); });
}

void PngWriter::finish() {
  Impl& m = *impl_;
  if (!m.out.complete()) return;
  m.run([](Impl& i) { png_write_end(i.png, nullptr); });
  m.out.close();
}

void write_png(const std::string& path, const Frame& frame) {
  const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (frame.color.empty() || pixels == 0) {
    throw Error(path + ": cannot write: the frame has no colour (shade it first)");
  }
  if (frame.color.size() != pixels) {
    throw Error(path + ": cannot write: the frame's colour has " +
                std::to_string(frame.color.size()) + " pixels, expected " + std::to_string(pixels));
  }
  const bool alpha = std::any_of(frame.color.begin(), frame.color.end(),
                                 [](const Rgba8& c) { return c.a != 255; });
  PngWriter png(path, frame.width, frame.height, alpha);
  const size_t width = static_cast<size_t>(frame.width);
  for (size_t y = 0; y < static_cast<size_t>(frame.height); ++y) {
    png.write_row(std::span(frame.color).subspan(y * width, width));
  }
  png.finish();
}

}  // namespace vsd
