// A set of indices kept as a bit each, 64 to a word of a std::vector<uint64_t>: which vertices a
// frame has projected, which triangles it has drawn.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vsd {

// The words that hold n bits.
inline size_t bit_words(size_t n) { return (n + 63) / 64; }

// Sets bit i; true if it was not set before.
inline bool insert_bit(std::vector<uint64_t>& bits, size_t i) {
  uint64_t& word = bits[i / 64];
  const uint64_t bit = uint64_t(1) << (i % 64);
  const bool fresh = (word & bit) == 0;
  word |= bit;
  return fresh;
}

}  // namespace vsd
