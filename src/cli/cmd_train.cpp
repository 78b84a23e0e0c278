// PLACEHOLDER until its issue lands: replace this whole file.
#include <stdexcept>
#include "cli/commands.hpp"
namespace pushview::cli {
void register_train_completion(CLI::App& app) {
  auto* sub = app.add_subcommand("train-completion", "(not built yet)");
  sub->callback([] { throw std::runtime_error("'train-completion' is not implemented yet"); });
}
}  // namespace pushview::cli
