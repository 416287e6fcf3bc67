// vsd::Error: every user-facing failure (bad file, bad flag, unsupported feature) is one of these,
// with a one-line message that names the file or element and the reason.
#pragma once

#include <stdexcept>
#include <string>

#include "vsd/export.hpp"

namespace vsd {

class VSD_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace vsd
