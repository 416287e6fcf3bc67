// Line and token scanning over a whole-file buffer, shared by the OFF and OBJ readers.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "vsd/error.hpp"

namespace vsd::io {

[[noreturn]] inline void fail_at(const std::string& path, size_t line, const std::string& reason) {
  throw Error(path + ":" + std::to_string(line) + ": " + reason);
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// The lines of a buffer, numbered from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : rest_(text) {}

  // The next raw line without its '\n'; false at the end of the buffer.
  bool next_raw(std::string_view& line) {
    if (rest_.empty()) return false;
    const void* nl = std::memchr(rest_.data(), '\n', rest_.size());
    const size_t n =
        nl ? static_cast<size_t>(static_cast<const char*>(nl) - rest_.data()) : rest_.size();
    line = rest_.substr(0, n);
    rest_.remove_prefix(nl ? n + 1 : n);
    ++number_;
    return true;
  }

  // The next line with text left after removing a '#' comment and surrounding blanks.
  bool next_content(std::string_view& line) {
    while (next_raw(line)) {
      line = trim(strip_comment(line));
      if (!line.empty()) return true;
    }
    return false;
  }

  // Number of the line last returned (at the end: the number of lines).
  size_t number() const { return number_; }
  // The buffer after the last line returned.
  std::string_view rest() const { return rest_; }

  static std::string_view strip_comment(std::string_view line) {
    const void* hash = std::memchr(line.data(), '#', line.size());
    return hash ? line.substr(0, static_cast<size_t>(static_cast<const char*>(hash) - line.data()))
                : line;
  }

 private:
  std::string_view rest_;
  size_t number_ = 0;
};

// Blank-separated tokens of one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}

  bool next(std::string_view& token) {
    size_t i = 0;
    while (i < rest_.size() && is_space(rest_[i])) ++i;
    if (i == rest_.size()) {
      rest_ = {};
      return false;
    }
    size_t j = i;
    while (j < rest_.size() && !is_space(rest_[j])) ++j;
    token = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    return true;
  }

  // What is left of the line, trimmed.
  std::string_view rest() const { return trim(rest_); }

 private:
  std::string_view rest_;
};

// A whole token as a float; false if it is not a number. Overflow gives +-inf (so the caller
// reports a non-finite value), underflow gives a denormal or zero.
inline bool parse_float(std::string_view token, float& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ptr != last) return false;
  if (ec == std::errc::result_out_of_range) {
    const double d = std::strtod(std::string(first, last).c_str(), nullptr);
    constexpr double kMax = std::numeric_limits<float>::max();
    constexpr float kInf = std::numeric_limits<float>::infinity();
    value = d > kMax ? kInf : d < -kMax ? -kInf : static_cast<float>(d);
    return true;
  }
  return ec == std::errc();
}

// A whole token as an integer; false if it is not one (or does not fit in 64 bits).
inline bool parse_int(std::string_view token, int64_t& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ptr == last && ec == std::errc();
}

// A token quoted for an error message: at most 32 characters, unprintable bytes as '?'.
inline std::string quote(std::string_view token) {
  std::string s = "'";
  for (size_t i = 0; i < token.size() && i < 32; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    s += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  if (token.size() > 32) s += "...";
  return s + "'";
}

// How a vertex fails whose coordinate `token` parse_float read as non-finite: a finite number
// beyond float range ("1e39") is named as such, not as the infinity it became.
inline std::string non_finite_coordinate(std::string_view token) {
  double d = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), d);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && std::isfinite(d))) {
    return "has a coordinate beyond the float range (" + quote(token) + ")";
  }
  return "has a non-finite coordinate (" + quote(token) + ")";
}

}  // namespace vsd::io
