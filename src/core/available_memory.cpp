// How much memory the machine can still give this process, for refusing a frame up front.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>

#include "vsd/algorithm.hpp"

namespace vsd {

namespace {

// The first number in `path`, if it has one ("max" in a cgroup file has none).
bool read_number(const char* path, uint64_t& value) {
  std::ifstream in(path);
  return static_cast<bool>(in >> value);
}

}  // namespace

uint64_t available_memory() {
  uint64_t available = 0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    uint64_t kib = 0;
    if (key == "MemAvailable:" && meminfo >> kib) {
      available = kib * 1024;
      break;
    }
    meminfo.ignore(1 << 20, '\n');
  }
  if (available == 0) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) return UINT64_MAX;  // unknown: refuse nothing
    available = uint64_t(pages) * uint64_t(page);
  }
  // In a container the cgroup's limit, not the machine's memory, decides when the kernel kills us.
  uint64_t limit = 0, used = 0;
  if (read_number("/sys/fs/cgroup/memory.max", limit) &&
      read_number("/sys/fs/cgroup/memory.current", used)) {
    available = std::min(available, limit > used ? limit - used : 0);
  }
  return available;
}

}  // namespace vsd
