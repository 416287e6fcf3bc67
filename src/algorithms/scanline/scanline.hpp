#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& scanline_info();
std::unique_ptr<Algorithm> make_scanline();

}  // namespace vsd
