// The instruction sets the library's SIMD code was compiled for that this CPU runs: Highway picks
// one at run time, a test forces each in turn (hwy::SetSupportedTargetsForTest) to check that all
// of them, the emulated one included, give the same results.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <hwy/targets.h>

namespace vsd::test {

// As (name, target) pairs.
inline std::vector<std::pair<std::string, int64_t>> simd_targets() {
  std::vector<std::pair<std::string, int64_t>> targets;
  for (const int64_t t : hwy::SupportedAndGeneratedTargets()) {
    targets.emplace_back(hwy::TargetName(t), t);
  }
  return targets;
}

}  // namespace vsd::test
