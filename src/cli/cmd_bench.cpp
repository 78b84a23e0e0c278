// PLACEHOLDER until its issue lands: replace this whole file.
#include <stdexcept>
#include "cli/commands.hpp"
namespace pushview::cli {
void register_bench(CLI::App& app) {
  auto* sub = app.add_subcommand("bench", "(not built yet)");
  sub->callback([] { throw std::runtime_error("'bench' is not implemented yet"); });
}
}  // namespace pushview::cli
