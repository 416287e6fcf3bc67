#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& warnock_info();
std::unique_ptr<Algorithm> make_warnock();

}  // namespace vsd
