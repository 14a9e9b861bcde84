// Placeholder until the subcommand is written: it refuses to run.
#include <stdexcept>

#include "cli/commands.hpp"

namespace boomtab::cli {
void add_eval(CLI::App& app) {
  auto* sub = app.add_subcommand("eval", "(not yet available)");
  sub->callback([] { throw std::runtime_error("eval: not yet available in this build"); });
}
}  // namespace boomtab::cli
