#include <algorithm>
#include <cstdint>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO  // we write the file ourselves, to report errno
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include "output/write_file.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

void write_png(const std::string& path, const Frame& frame) {
  const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (frame.color.empty() || pixels == 0) {
    throw Error(path + ": cannot write: the frame has no colour (shade it first)");
  }
  if (frame.color.size() != pixels) {
    throw Error(path + ": cannot write: the frame's colour has " +
                std::to_string(frame.color.size()) + " pixels, expected " + std::to_string(pixels));
  }
  check_png_size(path, frame.width, frame.height);
  // RGB unless some pixel is translucent: smaller files, same picture.
  const bool alpha = std::any_of(frame.color.begin(), frame.color.end(),
                                 [](const Rgba8& c) { return c.a != 255; });
  const int channels = alpha ? 4 : 3;
  std::vector<uint8_t> pixels_out;
  pixels_out.reserve(pixels * static_cast<size_t>(channels));
  for (const Rgba8& c : frame.color) {
    pixels_out.insert(pixels_out.end(), {c.r, c.g, c.b});
    if (alpha) pixels_out.push_back(c.a);
  }
  std::vector<uint8_t> encoded;
  auto append = [](void* context, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(context);
    const auto* bytes = static_cast<const uint8_t*>(data);
    out->insert(out->end(), bytes, bytes + size);
  };
  if (stbi_write_png_to_func(append, &encoded, frame.width, frame.height, channels,
                             pixels_out.data(), frame.width * channels) == 0) {
    throw Error(path + ": cannot write: PNG encoding failed");
  }
  write_file(path, encoded.data(), encoded.size());
}

void check_png_size(const std::string& path, int width, int height) {
  // stb's buffer of filtered rows, and its compressed copy (grown by doubling an int), must stay
  // within 2^30 bytes; counted with alpha, which is known only once the frame is shaded.
  constexpr uint64_t kMaxBytes = uint64_t{1} << 30;
  const uint64_t bytes = (4 * uint64_t(std::max(width, 0)) + 1) * uint64_t(std::max(height, 0));
  if (bytes > kMaxBytes) {
    throw Error(path + ": cannot write a " + std::to_string(width) + "×" + std::to_string(height) +
                " PNG: the encoder handles at most 2^30 bytes of rows ((4 × width + 1) × height; " +
                "16383×16383 at most when square)");
  }
}

}  // namespace vsd
