// PLACEHOLDER until its issue lands: replace this whole file.
#include <stdexcept>
#include "cli/commands.hpp"
namespace pushview::cli {
void register_gate(CLI::App& app) {
  auto* sub = app.add_subcommand("gate", "(not built yet)");
  sub->callback([] { throw std::runtime_error("'gate' is not implemented yet"); });
}
}  // namespace pushview::cli
