// `pushview`: the command-line front end. Errors in input files surface as
// one line naming the file and the problem, exit code 2.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "core/input_error.hpp"
#include "core/process_tuning.hpp"

int main(int argc, char** argv) {
  pushview::keep_large_buffers_in_heap();
  CLI::App app{"PushView: occluded-fruit perception and branch pushing (Gursoy et al.), with an evaluation harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pushview " PUSHVIEW_VERSION);
  namespace c = pushview::cli;
  c::register_run(app);
  c::register_config(app);
  c::register_synth(app);
  c::register_push_sim(app);
  c::register_validate(app);
  c::register_crop(app);
  c::register_bench(app);
  c::register_merge(app);
  c::register_render(app);
  c::register_gate(app);
  c::register_compare(app);
  c::register_train_completion(app);
  c::register_trial(app);
  c::register_trials(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const pushview::InputError& e) {
    std::fprintf(stderr, "pushview: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushview: error: %s\n", pushview::one_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
