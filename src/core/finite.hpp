// Whether every component of a vector or matrix is finite (neither infinite nor NaN): what input
// checks ask of positions, transforms and cameras.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace vsd {

template <glm::length_t L, class T, glm::qualifier Q>
bool finite(const glm::vec<L, T, Q>& v) {
  bool all = true;  // no early exit: a loop over many checks them as vectors
  for (glm::length_t i = 0; i < L; ++i) all &= std::isfinite(v[i]);
  return all;
}

template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
bool finite(const glm::mat<C, R, T, Q>& m) {
  bool all = true;
  for (glm::length_t c = 0; c < C; ++c) all &= finite(m[c]);
  return all;
}

}  // namespace vsd
