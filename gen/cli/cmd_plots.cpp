// Placeholder until the subcommand is written: it refuses to run.
#include <stdexcept>

#include "cli/commands.hpp"

namespace boomtab::cli {
void add_plots(CLI::App& app) {
  auto* sub = app.add_subcommand("plots", "(not yet available)");
  sub->callback([] { throw std::runtime_error("plots: not yet available in this build"); });
}
}  // namespace boomtab::cli
