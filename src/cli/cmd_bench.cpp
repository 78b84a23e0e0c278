// `pushview bench --scenes DIR --out DIR [--jobs N] [--config F]
// [--also-completion NAME ...] [--target auto|oracle|both] [--no-report]
// [--quiet] [--summary-out F] [--shard I/N]`: the benchmark of
// src/bench/bench.hpp, with the CLI's estimator factory and sim's push
// simulator bound in. Exit 0 when at least one scene was scored (failed
// scenes are recorded in metrics.json and the report) or, with --shard,
// whenever the shard's files were written (the merge judges the whole); 2
// when the dataset or config is invalid or no scene could be run.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "cli/commands.hpp"
#include "cli/estimator_factory.hpp"

#include "dataset/atomic_write.hpp"
#include "bench/bench.hpp"
#include "bench/bench_scenes.hpp"
#include "dataset/config_io.hpp"
#include "core/input_error.hpp"
#include "metrics/bootstrap.hpp"
#include "report/compare.hpp"

#if __has_include("sim/push_sim.hpp")
#include "sim/push_sim.hpp"
#include "sim/scene_model.hpp"
#define PUSHVIEW_HAVE_PUSH_SIM 1
#endif

namespace pushview::cli {

namespace {

metrics::PushSimulator push_simulator() {
#ifdef PUSHVIEW_HAVE_PUSH_SIM
  return [](const Scene& scene, const Eigen::Vector3d& point, const Eigen::Vector3d& dir, double dist) {
    const auto out = simulate_push(scene, point, dir, dist);
    return metrics::SimulatedPush{out.before, out.after};
  };
#else
  return nullptr;
#endif
}

// The simulator's own reader of the push_model object, run on every scene
// that has one.
std::function<void(const Scene&)> push_model_check() {
#ifdef PUSHVIEW_HAVE_PUSH_SIM
  return [](const Scene& scene) { sim::model_from_json(*scene.push_model); };
#else
  return nullptr;
#endif
}

// How far each summary figure would move on another draw of scenes
// (metrics/bootstrap.hpp), on one line.
void print_intervals(const std::vector<SceneScore>& scenes) {
  const auto ci = summary_intervals(scenes);
  if (ci.empty()) return;
  std::string line;
  char buf[96];
  for (const auto& m : summary_metric_names())
    if (auto it = ci.find(m); it != ci.end()) {
      std::snprintf(buf, sizeof buf, " %s %.3f-%.3f", m.c_str(), it->second.lo, it->second.hi);
      line += buf;
    }
  std::printf("bench: 95%% CI (bootstrap over the scenes):%s\n", line.c_str());
}

// One bench run with its console lines; returns the run. A whole run that
// scored nothing is an error; a shard may be empty (the merge judges).
BenchRun run_and_print(const BenchOptions& opt, const std::string& shard) {
  const BenchRun run = run_bench(opt, [](const RunConfig& c) { return make_estimator(c); }, push_simulator());
  int failed = 0;
  for (const auto& s : run.scenes) failed += s.error.empty() ? 0 : 1;
  std::printf("bench%s: %zu scenes, %d failed, %.1f s, target %s |%s\n",
              shard.empty() ? "" : (" shard " + shard).c_str(), run.scenes.size(), failed, run.times.wall_total,
              to_string(opt.target), summary_line(run.summary).c_str());
  std::printf("bench: wrote %s/metrics.json, metrics.csv%s\n", opt.out_dir.c_str(),
              run.report_path.empty() ? "" : ", report.html");
  if (shard.empty()) print_intervals(run.scenes);
  if (run.summary.scenes == 0 && shard.empty())
    throw InputError(opt.scenes_dir, "no scene could be run (" + std::to_string(failed) + " failed; reasons in " +
                                         opt.out_dir + "/metrics.json)");
  return run;
}

// The two target modes side by side per lighting, fruit and visible bin.
void print_modes_table(const BenchRun& automatic, const BenchRun& oracle) {
  for (GroupBy by : {GroupBy::Lighting, GroupBy::Fruit, GroupBy::VisibleBin}) {
    const auto a = group_summaries(automatic.scenes, by);
    const auto o = group_summaries(oracle.scenes, by);
    std::printf("bench: by %s (auto | oracle)\n", to_string(by));
    for (size_t i = 0; i < a.size(); ++i) {
      const Summary* os = nullptr;
      for (const auto& [k, v] : o)
        if (k == a[i].first) os = &v;
      std::printf("  %-12s n=%-3d auto:%s\n  %-12s       oracle:%s\n", a[i].first.c_str(), a[i].second.scenes,
                  summary_line(a[i].second).c_str(), "", os ? summary_line(*os).c_str() : " n/a");
    }
  }
}

}  // namespace

void register_bench(CLI::App& app) {
  struct Opts {
    std::string scenes, out, config, summary_out, shard, target = "auto";
    int jobs = 0;
    std::vector<std::string> also;
    bool no_report = false, quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("bench", "Run the pipeline on every scene of a dataset; write metrics.json, "
                                          "metrics.csv, report.html and each scene's result");
  sub->add_option("--scenes", o->scenes, "Dataset: a directory of scene directories")->required();
  sub->add_option("--out", o->out, "Output directory")->required();
  sub->add_option("--jobs", o->jobs, "Scenes in parallel (default: hardware threads)")->check(CLI::NonNegativeNumber);
  sub->add_option("--config", o->config, "Run config JSON (pipeline parameters, completion estimator)");
  sub->add_option("--also-completion", o->also,
                  "Also run each scene with this completion estimator (ellipse|unet), for the side-by-side section")
      ->expected(1, -1);
  sub->add_option("--target", o->target,
                  "auto: the pipeline chooses the target; oracle: each scene's target centre is requested; "
                  "both: OUT/auto and OUT/oracle, side by side in OUT/compare.html")
      ->check(CLI::IsMember({"auto", "oracle", "both"}));
  sub->add_flag("--no-report", o->no_report, "Skip report.html (and its 3D views and charts)");
  sub->add_flag("--quiet", o->quiet, "No progress bar");
  sub->add_option("--shard", o->shard,
                  "Run only shard I of N (1 <= I <= N): the scenes at sorted positions k with k mod N = I-1; "
                  "combine the shards with `pushview merge`");
  sub->add_option("--summary-out", o->summary_out,
                  "Also write the summary alone to this file (e.g. reports/baseline.json, for `pushview gate`); "
                  "with --target both, the auto summary, the oracle one under summary_oracle");
  sub->callback([o] {
    BenchOptions opt;
    opt.scenes_dir = o->scenes;
    opt.out_dir = o->out;
    opt.jobs = o->jobs;
    opt.config = with_line_estimator(o->config.empty() ? RunConfig{} : load_run_config(o->config));
    opt.also_completion = o->also;
    opt.report = !o->no_report;
    opt.progress = !o->quiet;
    opt.check_push_model = push_model_check();
    if (!o->shard.empty()) std::tie(opt.shard_index, opt.shard_count) = parse_shard_spec(o->shard);
    namespace fs = std::filesystem;
    const bool both = o->target == "both";
    std::optional<BenchRun> oracle, automatic;
    if (o->target == "oracle" || both) {
      BenchOptions oo = opt;
      oo.target = TargetMode::Oracle;
      if (both) oo.out_dir = (fs::path(o->out) / "oracle").string();
      oracle = run_and_print(oo, o->shard);
    }
    if (o->target == "auto" || both) {
      BenchOptions ao = opt;
      if (both) ao.out_dir = (fs::path(o->out) / "auto").string();
      automatic = run_and_print(ao, o->shard);
    }
    if (automatic && oracle) {
      print_modes_table(*automatic, *oracle);
      const std::string page = write_compare((fs::path(o->out) / "auto").string(),
                                             (fs::path(o->out) / "oracle").string(), o->out, opt.report);
      std::printf("bench: wrote %s (auto | oracle)\n", page.c_str());
    }
    if (!o->summary_out.empty()) {
      // The main summary is the auto one; with --target both the oracle one
      // goes beside it as <name>-oracle.json, for its own gate.
      const BenchRun& main_run = automatic ? *automatic : *oracle;
      if (main_run.summary.scenes > 0) {
        write_file_atomic(o->summary_out, bench_summary_file(main_run.summary, o->scenes, opt.config.completion,
                                                             automatic ? "auto" : "oracle"));
        std::printf("bench: wrote %s\n", o->summary_out.c_str());
      }
      if (automatic && oracle && oracle->summary.scenes > 0) {
        const fs::path p(o->summary_out);
        const std::string oracle_out = (p.parent_path() / (p.stem().string() + "-oracle" + p.extension().string())).string();
        write_file_atomic(oracle_out, bench_summary_file(oracle->summary, o->scenes, opt.config.completion, "oracle"));
        std::printf("bench: wrote %s\n", oracle_out.c_str());
      }
    }
  });
}

}  // namespace pushview::cli
