// vsd: visible-surface determination from the command line. See docs/cli.md.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "vsd/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vsd: visible-surface determination — every classic hidden-surface algorithm"};
  app.require_subcommand(1);
  vsd::cli::add_render(app);
  vsd::cli::add_bench(app);
  vsd::cli::add_algos(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {  // one line, like every other error
    std::fprintf(stderr, "vsd: error: %s (see vsd --help)\n", e.what());
    return 2;
  } catch (const vsd::Error& e) {
    std::fprintf(stderr, "vsd: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsd: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
