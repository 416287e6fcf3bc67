#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "output/write_file.hpp"
#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

struct NpyWriter::Impl {
  RowFile out;
  Type type;
  std::vector<char> swapped;  // a row in little-endian order, on big-endian machines only

  Impl(const std::string& path, int w, int h, Type t) : out(path, w, h), type(t) {}

  // Values are 4 bytes either type; NPY's are little-endian.
  void write_row(const void* data, size_t size, Type given) {
    if (given != type) {
      throw Error(out.file.error(std::string("a row of ") +
                                 (given == Type::kInt32 ? "ids" : "depths") + " for an array of " +
                                 (type == Type::kInt32 ? "ids" : "depths")));
    }
    out.add_row(size);
    if constexpr (std::endian::native == std::endian::little) {
      out.file.write(data, size * 4);
    } else {
      swapped.resize(size * 4);
      const char* in = static_cast<const char*>(data);
      for (size_t i = 0; i < size * 4; ++i) swapped[i] = in[i / 4 * 4 + 3 - i % 4];
      out.file.write(swapped.data(), swapped.size());
    }
  }
};

// NPY format 1.0: magic, version, little-endian header length, then a Python dict literal padded
// with spaces and a newline so that the data starts on a 64-byte boundary.
NpyWriter::NpyWriter(const std::string& path, int width, int height, Type type)
    : impl_(std::make_unique<Impl>(path, width, height, type)) {
  if (width < 0 || height < 0) throw Error(impl_->out.file.error("a negative shape"));
  std::string dict = std::string("{'descr': '") + (type == Type::kInt32 ? "<i4" : "<f4") +
                     "', 'fortran_order': False, 'shape': (" + std::to_string(height) + ", " +
                     std::to_string(width) + "), }";
  const size_t prefix = 6 + 2 + 2;
  const size_t total = (prefix + dict.size() + 1 + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict.push_back('\n');
  std::string header("\x93NUMPY\x01\x00", 8);
  header.push_back(static_cast<char>(dict.size() & 0xff));
  header.push_back(static_cast<char>(dict.size() >> 8));
  header += dict;
  impl_->out.file.write(header.data(), header.size());
}

NpyWriter::~NpyWriter() = default;

void NpyWriter::write_row(std::span<const int32_t> row) {
  impl_->write_row(row.data(), row.size(), Type::kInt32);
}

void NpyWriter::write_row(std::span<const float> row) {
  static_assert(sizeof(float) == 4);
  impl_->write_row(row.data(), row.size(), Type::kFloat32);
}

void NpyWriter::finish() {
  if (impl_->out.complete()) impl_->out.close();
}

namespace {

template <typename T>
void write_npy(const std::string& path, const Frame& frame, const std::vector<T>& data,
               NpyWriter::Type type, const char* what) {
  const size_t pixels = static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height);
  if (data.size() != pixels) {
    throw Error(path + ": cannot write: the frame's " + what + " has " +
                std::to_string(data.size()) + " pixels, expected " + std::to_string(pixels));
  }
  NpyWriter npy(path, frame.width, frame.height, type);
  const size_t width = static_cast<size_t>(frame.width);
  for (size_t y = 0; y < static_cast<size_t>(frame.height); ++y) {
    npy.write_row(std::span(data).subspan(y * width, width));
  }
  npy.finish();
}

}  // namespace

void write_ids_npy(const std::string& path, const Frame& frame) {
  write_npy(path, frame, frame.face, NpyWriter::Type::kInt32, "face ids");
}

void write_depth_npy(const std::string& path, const Frame& frame) {
  write_npy(path, frame, frame.depth, NpyWriter::Type::kFloat32, "depth");
}

}  // namespace vsd
