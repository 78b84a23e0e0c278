// PLACEHOLDER until its issue lands: replace this whole file.
#include <stdexcept>
#include "cli/commands.hpp"
namespace pushview::cli {
void register_render(CLI::App& app) {
  auto* sub = app.add_subcommand("render", "(not built yet)");
  sub->callback([] { throw std::runtime_error("'render' is not implemented yet"); });
}
}  // namespace pushview::cli
