#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

const AlgorithmInfo& abuffer_info();
std::unique_ptr<Algorithm> make_abuffer();

}  // namespace vsd
