#include <cmath>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "output/write_file.hpp"
#include "vsd/io.hpp"

namespace vsd {

void write_stats_json(const std::string& path, const Frame& frame, const std::string& algorithm) {
  nlohmann::ordered_json stats = nlohmann::ordered_json::object();
  for (const auto& [name, value] : frame.stats.entries()) {
    // Counters are doubles in Stats; print whole numbers (up to 2^53, exact in a double) as
    // integers.
    if (std::isfinite(value) && value == std::floor(value) &&
        std::fabs(value) <= 9007199254740992.0) {
      stats[name] = static_cast<int64_t>(value);
    } else {
      stats[name] = value;
    }
  }
  nlohmann::ordered_json j;
  j["algorithm"] = algorithm;
  j["width"] = frame.width;
  j["height"] = frame.height;
  j["stats"] = std::move(stats);
  const std::string text = j.dump(2) + "\n";
  write_file(path, text.data(), text.size());
}

}  // namespace vsd
