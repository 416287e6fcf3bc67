// SplitMix64's finaliser: a small, fast, well-mixed 64-bit hash, the same on every build (random
// choices that must not depend on the platform, colours per id, hashes of sets).
#pragma once

#include <cstdint>

namespace vsd {

inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace vsd
