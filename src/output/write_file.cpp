#include "output/write_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "vsd/error.hpp"
#include "vsd/io.hpp"

namespace vsd {

OutputFile::OutputFile(const std::string& path) : path_(path) {
  errno = 0;
  file_ = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) fail(errno);
  struct stat st {};
  remove_on_failure_ = path != "-" && fstat(fileno(file_), &st) == 0 && S_ISREG(st.st_mode);
}

OutputFile::~OutputFile() {
  if (file_ == nullptr) return;
  if (file_ == stdout) {
    std::fflush(file_);
    return;
  }
  std::fclose(file_);
  if (remove_on_failure_) std::remove(path_.c_str());
}

int OutputFile::try_write(const void* data, size_t size) noexcept {
  errno = 0;
  if (size == 0 || std::fwrite(data, 1, size, file_) == size) return 0;
  return errno != 0 ? errno : EIO;
}

void OutputFile::write(const void* data, size_t size) {
  if (const int err = try_write(data, size); err != 0) fail(err);
}

void OutputFile::close() {
  std::FILE* f = file_;
  file_ = nullptr;  // closed either way; the destructor must not close it again
  errno = 0;
  // Standard output stays open: flushing it is its close.
  if ((f == stdout ? std::fflush(f) : std::fclose(f)) == 0) return;
  const int err = errno;
  if (remove_on_failure_) std::remove(path_.c_str());
  fail(err);
}

std::string OutputFile::error(const std::string& reason) const {
  return (path_ == "-" ? std::string("standard output") : path_) + ": cannot write: " + reason;
}

void OutputFile::fail(int err) const { throw Error(error(std::strerror(err != 0 ? err : EIO))); }

void RowFile::add_row(size_t size) {
  if (finished || rows == height) throw Error(file.error("more rows than the height"));
  if (size != static_cast<size_t>(width)) {
    throw Error(file.error("a row of " + std::to_string(size) + " values, expected " +
                           std::to_string(width)));
  }
  ++rows;
}

bool RowFile::complete() const {
  if (finished) return false;
  if (rows != height) {
    throw Error(
        file.error(std::to_string(rows) + " of " + std::to_string(height) + " rows written"));
  }
  return true;
}

void write_file(const std::string& path, const void* data, size_t size) {
  OutputFile file(path);
  file.write(data, size);
  file.close();
}

void write_text_file(const std::string& path, std::string_view text) {
  write_file(path, text.data(), text.size());
}

}  // namespace vsd
