// The subcommands of `vsd`, one file each.
#pragma once

#include <CLI/CLI.hpp>

namespace vsd::cli {

void add_render(CLI::App& app);
void add_bench(CLI::App& app);
void add_algos(CLI::App& app);
void add_occlusion(CLI::App& app);

}  // namespace vsd::cli
