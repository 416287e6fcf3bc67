#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "output/write_file.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {
namespace {

// NPY format 1.0: magic, version, little-endian header length, then a Python dict literal padded
// with spaces and a newline so that the data starts on a 64-byte boundary.
template <typename T>
void write_npy(const std::string& path, const Frame& frame, const std::vector<T>& data,
               const char* descr, const char* what) {
  const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (data.size() != pixels) {
    throw Error(path + ": cannot write: the frame's " + what + " has " +
                std::to_string(data.size()) + " pixels, expected " + std::to_string(pixels));
  }
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(frame.height) + ", " + std::to_string(frame.width) + "), }";
  const size_t prefix = 6 + 2 + 2;
  const size_t total = (prefix + dict.size() + 1 + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict.push_back('\n');

  std::vector<char> out(total + data.size() * sizeof(T));
  std::memcpy(out.data(), "\x93NUMPY\x01\x00", 8);
  out[8] = static_cast<char>(dict.size() & 0xff);
  out[9] = static_cast<char>(dict.size() >> 8);
  std::memcpy(out.data() + prefix, dict.data(), dict.size());
  char* body = out.data() + total;
  if constexpr (std::endian::native == std::endian::little) {
    if (!data.empty()) std::memcpy(body, data.data(), data.size() * sizeof(T));
  } else {
    for (size_t i = 0; i < data.size(); ++i) {
      char bytes[sizeof(T)];
      std::memcpy(bytes, &data[i], sizeof(T));
      for (size_t b = 0; b < sizeof(T); ++b) body[i * sizeof(T) + b] = bytes[sizeof(T) - 1 - b];
    }
  }
  write_file(path, out.data(), out.size());
}

}  // namespace

void write_ids_npy(const std::string& path, const Frame& frame) {
  static_assert(sizeof(frame.face[0]) == 4);
  write_npy(path, frame, frame.face, "<i4", "face ids");
}

void write_depth_npy(const std::string& path, const Frame& frame) {
  static_assert(sizeof(frame.depth[0]) == 4);
  write_npy(path, frame, frame.depth, "<f4", "depth");
}

}  // namespace vsd
