// boomtab: mass properties of spinning spacecraft with radial wire booms.
#include <cstdio>
#include <exception>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "tables/build_table.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "boomtab: mass properties, tables and break location for spinning "
      "spacecraft with radial wire booms"};
  app.require_subcommand(1);
  // For help2man and bug reports: the tool's version, then the library's.
  app.set_version_flag("--version", std::string(boomtab::kGeneratorVersion) +
                                        "\nC library " BT_VERSION_STRING " (boomtab.h)");
  boomtab::cli::add_solve(app);
  boomtab::cli::add_sweep(app);
  boomtab::cli::add_calibrate(app);
  boomtab::cli::add_report(app);
  boomtab::cli::add_bench(app);
  boomtab::cli::add_plots(app);
  boomtab::cli::add_gen(app);
  boomtab::cli::add_inspect(app);
  boomtab::cli::add_eval(app);
  boomtab::cli::add_invert(app);
  boomtab::cli::add_locate(app);
  boomtab::cli::add_locate_plots(app);
  boomtab::cli::add_synth(app);
  boomtab::cli::add_diagnose(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "boomtab: %s\n", e.what());
    return 1;
  }
  return 0;
}
