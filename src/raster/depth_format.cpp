#include "raster/depth_format.hpp"

namespace vsd {

const char* depth_format_name(DepthFormat f) {
  switch (f) {
    case DepthFormat::kFloat32:
      return "float32";
    case DepthFormat::kUnorm24:
      return "unorm24";
    case DepthFormat::kUnorm16:
      return "unorm16";
    case DepthFormat::kReversedFloat32:
      return "reversed-float32";
  }
  return "?";
}

}  // namespace vsd
