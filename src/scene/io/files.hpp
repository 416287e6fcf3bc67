// What one load may read: regular files only, of bounded size, and files a scene refers to only
// inside the folders the user allows (the folder of the file named to load_scene, by default).
// A service that loads files sent by others relies on this: a scene cannot make it read
// /etc/passwd, block on a FIFO or a terminal, or read /dev/zero without end.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "vsd/io.hpp"

namespace vsd::io {

class FileAccess {
 public:
  // `root` is the file the user named; its folder and options.allowed_folders are allowed.
  FileAccess(const std::string& root, const LoadOptions& options);

  // The whole file. Throws vsd::Error "<path>: <reason>": cannot open, not a regular file (names
  // what it is: a FIFO, a directory, a device), or over the size limit.
  std::string read(const std::string& path) const;

  // The path that `reference` (written in `referrer`: relative to its folder, or absolute) names.
  // Throws vsd::Error "<where>: '<reference>' is outside ..." unless it lies, symbolic links
  // resolved, inside an allowed folder. The file need not exist.
  std::string resolve(const std::string& referrer, std::string_view reference,
                      const std::string& where) const;

  // Largest file read, in bytes.
  uint64_t max_file_bytes() const { return max_file_bytes_; }

 private:
  std::vector<std::filesystem::path> allowed_;  // canonical, absolute
  uint64_t max_file_bytes_;
};

}  // namespace vsd::io
