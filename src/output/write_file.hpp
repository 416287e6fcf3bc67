// Writing a whole file at once, with the one-line error every writer reports.
#pragma once

#include <cstddef>
#include <string>

namespace vsd {

// Writes `size` bytes to `path` (replacing it), or to standard output when `path` is "-". Throws
// vsd::Error("<path>: cannot write: <reason>").
void write_file(const std::string& path, const void* data, size_t size);

}  // namespace vsd
