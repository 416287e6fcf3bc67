#include "output/write_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

void write_file(const std::string& path, const void* data, size_t size) {
  const bool to_stdout = path == "-";
  auto fail = [&](int err) {
    throw Error((to_stdout ? std::string("standard output") : path) +
                ": cannot write: " + std::strerror(err != 0 ? err : EIO));
  };
  errno = 0;
  std::FILE* f = to_stdout ? stdout : std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail(errno);
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  const int write_err = errno;
  // fclose (fflush for standard output, which stays open) flushes, so a full disk may only show
  // up here.
  const bool closed = (to_stdout ? std::fflush(f) : std::fclose(f)) == 0;
  if (!written) fail(write_err);
  if (!closed) fail(errno);
}

void write_text_file(const std::string& path, std::string_view text) {
  write_file(path, text.data(), text.size());
}

}  // namespace vsd
