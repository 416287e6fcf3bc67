#include "output/write_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "vsd/error.hpp"

namespace vsd {

void write_file(const std::string& path, const void* data, size_t size) {
  auto fail = [&](int err) {
    throw Error(path + ": cannot write: " + std::strerror(err != 0 ? err : EIO));
  };
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail(errno);
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  const int write_err = errno;
  // fclose flushes, so a full disk may only show up here.
  const bool closed = std::fclose(f) == 0;
  if (!written) fail(write_err);
  if (!closed) fail(errno);
}

}  // namespace vsd
