// vsd: visible-surface determination from the command line. See docs/cli.md.
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "messages.hpp"

int main(int argc, char** argv) {
  CLI::App app{"vsd: visible-surface determination — every classic hidden-surface algorithm"};
  app.set_version_flag("--version", "vsd " VSD_VERSION, "print the version and exit");
  app.require_subcommand(1);
  vsd::cli::add_render(app);
  vsd::cli::add_bench(app);
  vsd::cli::add_algos(app);
  vsd::cli::add_occlusion(app);
  // Every failure is one bounded line (vsd::cli::print_message), whatever the exception carries.
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    vsd::cli::print_message("error", std::string(e.what()) + " (see vsd --help)");
    return 2;
  } catch (const std::bad_alloc&) {  // outside any phase the commands name
    vsd::cli::print_message("error", "out of memory");
    return 1;
  } catch (const std::exception& e) {  // vsd::Error, and anything a library throws
    vsd::cli::print_message("error", e.what());
    return 1;
  }
  return 0;
}
