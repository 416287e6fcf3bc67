#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& zbuffer_info();
std::unique_ptr<Algorithm> make_zbuffer();

}  // namespace vsd
