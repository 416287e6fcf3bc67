#include "messages.hpp"

#include <algorithm>
#include <cstdio>

namespace vsd::cli {

std::string one_line(std::string_view text, size_t max_bytes) {
  std::string line;
  line.reserve(std::min(text.size(), max_bytes));
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    line += u < 0x20 || u == 0x7f ? ' ' : c;
  }
  if (line.size() <= max_bytes) return line;
  constexpr std::string_view kEllipsis = "...";
  size_t cut = max_bytes - kEllipsis.size();
  // Back off to the start of a UTF-8 character, never inside one.
  while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
  line.resize(cut);
  return line + std::string(kEllipsis);
}

void print_message(std::string_view kind, std::string_view text) {
  const std::string prefix = "vsd: " + std::string(kind) + ": ";
  const std::string line = prefix + one_line(text, kMaxLineBytes - prefix.size() - 1);
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace vsd::cli
