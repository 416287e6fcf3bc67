// What vsd says on stderr: every message is one line of bounded length, whatever it carries.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace vsd::cli {

// At most this many bytes per line, "vsd: error: " and the newline included.
inline constexpr size_t kMaxLineBytes = 500;

// `text` as one line: control characters (newlines, tabs, escapes) become spaces and, past
// `max_bytes`, it is cut at a character boundary and ends in "...".
std::string one_line(std::string_view text, size_t max_bytes);

// Prints "vsd: <kind>: <text>\n" on stderr as one bounded line (kind: error, warning, note).
void print_message(std::string_view kind, std::string_view text);

}  // namespace vsd::cli
