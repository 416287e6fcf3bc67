#include "scene/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "scene/io/text.hpp"
#include "vsd/error.hpp"

namespace vsd::io {

namespace fs = std::filesystem;

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string bytes_text(uint64_t n) {
  char s[32];
  if (n >= (uint64_t{1} << 30)) {
    std::snprintf(s, sizeof s, "%.1f GiB", static_cast<double>(n) / double(uint64_t{1} << 30));
  } else if (n >= (uint64_t{1} << 20)) {
    std::snprintf(s, sizeof s, "%.1f MiB", static_cast<double>(n) / double(uint64_t{1} << 20));
  } else {
    std::snprintf(s, sizeof s, "%llu bytes", static_cast<unsigned long long>(n));
  }
  return s;
}

// Absolute, with '.', '..' and symbolic links resolved as far as the path exists.
fs::path canonical_path(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // the trailing "" of "/a/b/"
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

FileAccess::FileAccess(const std::string& root, const LoadOptions& options)
    : max_file_bytes_(options.max_file_bytes) {
  allowed_.push_back(canonical_path(fs::path(root)).parent_path());
  for (const std::string& folder : options.allowed_folders) {
    allowed_.push_back(canonical_path(fs::path(folder)));
  }
}

std::string FileAccess::read(const std::string& path) const {
  auto fail = [&](const std::string& reason) -> void { throw Error(path + ": " + reason); };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused just below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) fail(std::string("cannot open: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    fail(std::string("cannot read: ") + kind_of(st.st_mode) + ", not a file");
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > max_file_bytes_) {
    fail("is " + bytes_text(size) + ", over the limit of " + bytes_text(max_file_bytes_) +
         " per file");
  }
  // Exactly the size fstat gave: a file that grows while we read cannot make us read more.
  std::string text(static_cast<size_t>(size), '\0');
  size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;  // truncated while reading: what is there is what the reader judges
    got += static_cast<size_t>(n);
  }
  text.resize(got);
  return text;
}

std::string FileAccess::resolve(const std::string& referrer, std::string_view reference,
                                const std::string& where) const {
  fs::path p{std::string(reference)};
  if (p.is_relative()) p = fs::path(referrer).parent_path() / p;
  const fs::path c = canonical_path(p);
  for (const fs::path& folder : allowed_) {
    if (is_inside(c, folder)) return p.string();
  }
  throw Error(where + ": " + quote(reference) + " is outside the scene's folder " +
              allowed_.front().string() + " (allow other folders with --allow-path DIR)");
}

}  // namespace vsd::io
