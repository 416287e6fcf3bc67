#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& hzb_info();
std::unique_ptr<Algorithm> make_hzb();

}  // namespace vsd
