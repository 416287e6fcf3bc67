// Writing files with the one-line error every writer reports.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace vsd {

// A file being written, or standard output when the path is "-". Every write is checked. A file
// not closed by close() (an error on the way, an exception elsewhere) is removed again when it is
// a regular file, so a failed or abandoned write leaves no file that looks whole; standard output
// and devices are left as they are.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);  // throws vsd::Error when it cannot be opened
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Throws vsd::Error("<path>: cannot write: <reason>").
  void write(const void* data, size_t size);
  // For C callbacks, which must not throw: the errno of a failed write, else 0.
  int try_write(const void* data, size_t size) noexcept;
  // Flushes and closes (a full disk may only show here); throws as write does.
  void close();
  // "<path>: cannot write: <strerror(err)>" ("standard output" for "-").
  std::string error(const std::string& reason) const;
  [[noreturn]] void fail(int err) const;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool remove_on_failure_ = false;
};

// What a row writer (vsd::PngWriter, vsd::NpyWriter) keeps: the file, the picture's shape and the
// rows written so far.
struct RowFile {
  OutputFile file;
  int width, height;
  int rows = 0;
  bool finished = false;

  RowFile(const std::string& path, int w, int h) : file(path), width(w), height(h) {}
  // Throws vsd::Error unless a row of `size` values may come next; then counts it.
  void add_row(size_t size);
  // Throws vsd::Error unless every row came; false when finished already.
  bool complete() const;
  void close() { file.close(), finished = true; }
};

// Writes `size` bytes to `path` (replacing it), or to standard output when `path` is "-". Throws
// vsd::Error("<path>: cannot write: <reason>").
void write_file(const std::string& path, const void* data, size_t size);

}  // namespace vsd
