// Placeholder until the subcommand is written: it refuses to run.
#include <stdexcept>

#include "cli/commands.hpp"

namespace boomtab::cli {
void add_locate(CLI::App& app) {
  auto* sub = app.add_subcommand("locate", "(not yet available)");
  sub->callback([] { throw std::runtime_error("locate: not yet available in this build"); });
}
}  // namespace boomtab::cli
