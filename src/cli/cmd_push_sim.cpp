// PLACEHOLDER until its issue lands: replace this whole file.
#include <stdexcept>
#include "cli/commands.hpp"
namespace pushview::cli {
void register_push_sim(CLI::App& app) {
  auto* sub = app.add_subcommand("push-sim", "(not built yet)");
  sub->callback([] { throw std::runtime_error("'push-sim' is not implemented yet"); });
}
}  // namespace pushview::cli
