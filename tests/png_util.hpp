// Reading a PNG back in tests (stb_image, from Debian's libstb-dev), to look at what was written;
// and writing one with stb_image_write, vsd's encoder before libpng, to compare with.
#pragma once

#include <algorithm>
#include <filesystem>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include "vsd/frame.hpp"

namespace vsd::test {

struct Png {
  int width = 0, height = 0;
  std::vector<Rgba8> color;  // empty when the file could not be read
};

inline Png read_png(const std::filesystem::path& path) {
  Png p;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &channels, 4);
  if (!data) return p;
  p.color.resize(size_t(p.width) * p.height);
  for (size_t i = 0; i < p.color.size(); ++i) {
    p.color[i] = {data[4 * i], data[4 * i + 1], data[4 * i + 2], data[4 * i + 3]};
  }
  stbi_image_free(data);
  return p;
}

// RGBA when some pixel is translucent, else RGB, as vsd::write_png chooses.
inline bool write_png_with_stb(const std::filesystem::path& path, int w, int h,
                               const std::vector<Rgba8>& color) {
  const bool alpha = std::any_of(color.begin(), color.end(), [](Rgba8 c) { return c.a != 255; });
  std::vector<unsigned char> raw;
  for (const Rgba8& c : color) {
    raw.insert(raw.end(), {c.r, c.g, c.b});
    if (alpha) raw.push_back(c.a);
  }
  const int channels = alpha ? 4 : 3;
  return stbi_write_png(path.c_str(), w, h, channels, raw.data(), w * channels) != 0;
}

}  // namespace vsd::test
