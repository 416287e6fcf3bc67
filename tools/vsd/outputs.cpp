#include "outputs.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "vsd/error.hpp"

namespace vsd::cli {

void check_outputs(std::initializer_list<Output> outputs) {
  const char* on_stdout = nullptr;
  for (const Output& o : outputs) {
    if (o.path.empty()) continue;
    if (o.path == "-") {
      if (on_stdout != nullptr) {
        throw Error(std::string(on_stdout) + " - and " + o.flag +
                    " -: only one output can go to standard output");
      }
      on_stdout = o.flag;
      continue;
    }
    std::string ext = std::filesystem::path(o.path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (!ext.empty() && ext != o.extension) {
      throw Error(std::string(o.flag) + " " + o.path + ": written as " + o.format +
                  "; give a name ending in " + o.extension + " (or - for standard output)");
    }
  }
}

}  // namespace vsd::cli
