// Every `pushview` subcommand registers itself on the CLI11 app here; each
// lives in its own cmd_*.cpp and only maps arguments onto src/eval,
// src/render, src/sim and src/learn.
#pragma once

#include <CLI/CLI.hpp>

namespace pushview::cli {

void register_run(CLI::App& app);          // cmd_run.cpp      (issue: core)
void register_config(CLI::App& app);       // cmd_config.cpp   (issue: core)
void register_synth(CLI::App& app);        // cmd_synth.cpp    (issue: scenes)
void register_push_sim(CLI::App& app);     // cmd_push_sim.cpp (issue: scenes)
void register_validate(CLI::App& app);     // cmd_validate.cpp (issue: scenes)
void register_bench(CLI::App& app);        // cmd_bench.cpp    (issue: harness)
void register_render(CLI::App& app);       // cmd_render.cpp   (issue: harness)
void register_gate(CLI::App& app);         // cmd_gate.cpp     (issue: harness)
void register_compare(CLI::App& app);      // cmd_compare.cpp  (issue: harness)
void register_train_completion(CLI::App& app);  // cmd_train.cpp (issue: U-Net)

}  // namespace pushview::cli
