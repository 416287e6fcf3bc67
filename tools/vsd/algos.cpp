#include <cstdio>

#include "commands.hpp"
#include "vsd/algorithm.hpp"

namespace vsd::cli {

void add_algos(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("algos", "list the algorithms, one per line, with a short description");
  cmd->callback([] {
    for (const AlgorithmInfo& a : algorithms())
      std::printf("%-10s %s\n", a.name.c_str(), a.description.c_str());
  });
}

}  // namespace vsd::cli
