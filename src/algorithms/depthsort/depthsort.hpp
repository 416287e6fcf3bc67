#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& depthsort_info();
std::unique_ptr<Algorithm> make_depthsort();

}  // namespace vsd
