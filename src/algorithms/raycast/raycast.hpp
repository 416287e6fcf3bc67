#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& raycast_info();
std::unique_ptr<Algorithm> make_raycast();

}  // namespace vsd
