// Every `pushview` subcommand registers itself on the CLI11 app here; each
// lives in its own cmd_*.cpp and only maps arguments onto src/eval,
// src/render, src/sim and src/learn.
#pragma once

#include <CLI/CLI.hpp>

namespace pushview::cli {

void register_run(CLI::App& app);          // cmd_run.cpp
void register_config(CLI::App& app);       // cmd_config.cpp
void register_synth(CLI::App& app);        // cmd_synth.cpp
void register_push_sim(CLI::App& app);     // cmd_push_sim.cpp
void register_validate(CLI::App& app);     // cmd_validate.cpp
void register_crop(CLI::App& app);         // cmd_crop.cpp
void register_bench(CLI::App& app);        // cmd_bench.cpp
void register_merge(CLI::App& app);        // cmd_merge.cpp
void register_render(CLI::App& app);       // cmd_render.cpp
void register_gate(CLI::App& app);         // cmd_gate.cpp
void register_compare(CLI::App& app);      // cmd_compare.cpp
void register_train_completion(CLI::App& app);  // cmd_train.cpp
void register_trial(CLI::App& app);        // cmd_trial.cpp
void register_trials(CLI::App& app);       // cmd_trial.cpp

}  // namespace pushview::cli
