// Reading a PNG back in tests (stb_image, from Debian's libstb-dev), to look at what was written.
#pragma once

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

}  // namespace vsd::test
