#pragma once

#include <memory>

#include "vsd/algorithm.hpp"

namespace vsd {

std::unique_ptr<Algorithm> make_raycast();

}  // namespace vsd
