#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& bsp_info();
std::unique_ptr<Algorithm> make_bsp();

}  // namespace vsd
