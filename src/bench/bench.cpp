// Implements `pushview bench` (bench.hpp): a TBB arena of `jobs` threads
// loads, runs and scores the scenes and draws their 2D overlays; the calling
// thread takes each finished scene from a queue and does the VTK work (push
// simulation, and the 3D view of the scenes with a report card: the sample
// and the worst failures so far, worst_failures.hpp), writes their report
// images to disk and keeps only the score, then the charts and the output files are written
// (bench_files.hpp). At most a few scenes are in memory at once, so memory
// stays flat in the number of scenes.
#include "bench/bench.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "bench/bench_files.hpp"
#include "bench/bench_scenes.hpp"
#include "bench/orphaned_temp_files.hpp"
#include "bench/progress.hpp"
#include "bench/worst_failures.hpp"
#include "core/input_error.hpp"
#include "core/process_tuning.hpp"
#include "dataset/atomic_write.hpp"
#include "dataset/run_io.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/pipeline.hpp"
#include "report/overlay.hpp"
#include "report/report_html.hpp"
#include "report/report_render.hpp"

namespace pushview {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
// Scenes between two returns of free heap pages (process_tuning.hpp): often
// enough that the holes never add up, rarely enough to cost nothing.
constexpr size_t kTrimEveryScenes = 8;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Estimator {
  std::string name;
  std::shared_ptr<const CompletionEstimator> impl;
};

// One scene's state between the parallel stage and the calling thread;
// everything but `score` is freed when the scene is finished.
struct Work {
  BenchScene entry;
  SceneScore score;
  std::optional<Scene> scene;
  std::optional<Frame> frame;
  PipelineResult result;
  SceneImages images;
  bool ran = false;          // the primary pipeline run produced a result
  bool want_images = false;  // the report may show this scene's card
  // Per-part thread seconds of this scene.
  double load_s = 0, pipe_s = 0, alt_s = 0, metrics_s = 0, write_s = 0, overlay_s = 0;
};

// Output names a scene directory must not shadow.
bool is_output_name(const std::string& id) {
  return id == "metrics.json" || id == "metrics.csv" || id == "report.html";
}

EstimatorScore score_estimator(const std::string& name, const PipelineResult& r, const Scene& scene,
                               const SceneFruit& target,
                               double wall_ms) {
  EstimatorScore e;
  e.name = name;
  e.completion_iou = metrics::completion_iou(r, target);
  e.hidden_iou = metrics::hidden_iou(r, target);
  e.target_hit = metrics::target_hit(r, scene);
  if (e.target_hit) e.size_error = metrics::size_error(r, target);
  e.completion_ms = metrics::stage_ms(r.timings_ms, "complet");
  e.total_ms = metrics::stage_ms(r.timings_ms, "total").value_or(wall_ms);
  return e;
}

// Appends "what: detail" to a scene's failure reason.
void add_error(SceneScore& s, const std::string& what) { s.error += (s.error.empty() ? "" : "; ") + what; }

// Loads the scene; false (with the reason recorded) when it cannot be run.
bool load_step(Work& w) {
  const auto t0 = Clock::now();
  w.score.id = w.entry.id;
  if (!w.entry.problem.empty()) {
    w.score.error = "load: " + w.entry.problem;
    return false;
  }
  if (is_output_name(w.entry.id)) {
    w.score.error = "load: the scene id `" + w.entry.id + "` is the name of a bench output file";
    return false;
  }
  try {
    w.scene = load_scene(w.entry.dir, true);
    w.frame = frame_from_scene(*w.scene);
  } catch (const std::exception& e) {
    w.score.error = std::string("load: ") + e.what();
    w.scene.reset();
    w.frame.reset();
  }
  w.load_s = seconds_since(t0);
  if (!w.scene) return false;
  if (!w.scene->target()) {  // load_scene guarantees one; keep the guard for hand-made scenes
    w.score.error = "load: no target fruit";
    return false;
  }
  return true;
}

// A push model the simulator cannot read fails the scene (a push outcome of
// 0 would hide it when the pipeline chose no push).
void push_model_step(Work& w, const BenchOptions& opt) {
  if (!opt.check_push_model || !w.scene->push_model) return;
  try {
    opt.check_push_model(*w.scene);
  } catch (const std::exception& e) {
    add_error(w.score, std::string("push model: ") + e.what());
  }
}

// The run's pipeline config for one scene: in oracle mode the scene's
// target centre, projected, is the requested target pixel.
PipelineConfig scene_pipeline_config(const BenchOptions& opt, const Scene& sc) {
  PipelineConfig cfg = opt.config.pipeline;
  if (opt.target == TargetMode::Oracle) cfg.target_px = project_px(sc.camera, sc.target()->center_m);
  return cfg;
}

// The primary pipeline run and its scores. A pipeline that throws makes the
// scene a failure (listed with its reason, not scored).
void pipeline_step(Work& w, const BenchOptions& opt, const Estimator& est) {
  const Scene& sc = *w.scene;
  const SceneFruit& target = *sc.target();
  w.score.fruit = to_string(target.type);
  w.score.lighting = sc.lighting;
  w.score.visible_fraction = target.visible_fraction;

  auto t0 = Clock::now();
  try {
    w.result = run_pipeline(*w.frame, scene_pipeline_config(opt, sc), *est.impl);
    w.ran = true;
    w.score.status = to_string(w.result.status);
    if (w.result.status == Status::NoBranch) w.score.no_branch_reason = to_string(w.result.no_branch_reason);
  } catch (const std::exception& e) {
    w.result = PipelineResult{};
    w.score.status = "error";
    add_error(w.score, std::string("pipeline: ") + e.what());
  }
  const double pipe_ms = seconds_since(t0) * 1e3;
  w.pipe_s = pipe_ms / 1e3;
  if (!w.ran) return;

  t0 = Clock::now();
  try {
    w.score.completion_iou = metrics::completion_iou(w.result, target);
    w.score.hidden_iou = metrics::hidden_iou(w.result, target);
    w.score.target_hit = metrics::target_hit(w.result, sc);
    if (w.score.target_hit) w.score.size_error = metrics::size_error(w.result, target);
    w.score.lines = metrics::line_counts(w.result.lines, sc.branches);
    w.score.plausibility = metrics::push_plausibility(w.result, sc);
    w.score.timings_ms = w.result.timings_ms;
    w.score.estimators.push_back(score_estimator(est.name, w.result, sc, target, pipe_ms));
    w.score.scored = true;
  } catch (const std::exception& e) {  // e.g. a result mask of the wrong size
    add_error(w.score, std::string("metrics: ") + e.what());
  }
  w.metrics_s = seconds_since(t0);
}

// Every --also-completion estimator on the same frame.
void alternatives_step(Work& w, const BenchOptions& opt, const std::vector<Estimator>& est) {
  const auto t0 = Clock::now();
  const SceneFruit& target = *w.scene->target();
  for (size_t k = 1; k < est.size(); ++k) {
    auto ta = Clock::now();
    try {
      PipelineResult ra = run_pipeline(*w.frame, scene_pipeline_config(opt, *w.scene), *est[k].impl);
      w.score.estimators.push_back(score_estimator(est[k].name, ra, *w.scene, target, seconds_since(ta) * 1e3));
    } catch (const std::exception& e) {
      EstimatorScore es;
      es.name = est[k].name;
      es.error = e.what();
      w.score.estimators.push_back(es);
    }
  }
  w.alt_s = seconds_since(t0);
}

// Everything of one scene that may run on any worker thread (no VTK).
void process_scene(Work& w, const BenchOptions& opt, const std::vector<Estimator>& est, int dataset_scenes) {
  if (!load_step(w)) return;
  push_model_step(w, opt);
  pipeline_step(w, opt, est[0]);
  alternatives_step(w, opt, est);

  auto t0 = Clock::now();
  if (w.ran) {
    try {
      write_result_dir(w.result, w.score.id, (fs::path(opt.out_dir) / w.score.id).string());
    } catch (const std::exception& e) {
      add_error(w.score, std::string("write: ") + e.what());
    }
  }
  w.write_s = seconds_since(t0);

  // The overlay is cheap: drawn for every candidate card; the 3D view and
  // the files wait until the scene is known to have a card (finish_scene).
  w.want_images = opt.report && (!failure_reason(w.score).empty() ||
                                 in_report_sample(w.score.id, dataset_scenes, opt.report_sample));
  if (w.want_images) {
    t0 = Clock::now();
    try {
      w.images.overlay_jpg =
          encode_jpeg(draw_overlay(w.scene->bgr, w.result, w.scene->target(), w.scene->camera, 360));
    } catch (const std::exception& e) {
      w.images.note = std::string("overlay: ") + e.what();
    }
    w.overlay_s = seconds_since(t0);
  }
}

// Removes a scene's report images (an evicted card, or an earlier run's).
void remove_scene_images(const std::string& id, const BenchOptions& opt) {
  const fs::path dir = fs::path(opt.out_dir) / id;
  std::error_code ec;
  for (const char* name : {kOverlayFile, kView3dFile, kImageNoteFile}) fs::remove(dir / name, ec);
}

// The scene's report images, written beside its result (read back by the report).
void write_scene_images(Work& w, const BenchOptions& opt) {
  const fs::path dir = fs::path(opt.out_dir) / w.score.id;
  remove_scene_images(w.score.id, opt);  // none left from an earlier run into this directory
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    if (!w.images.overlay_jpg.empty()) write_file_atomic((dir / kOverlayFile).string(), w.images.overlay_jpg);
    if (!w.images.view3d_jpg.empty()) write_file_atomic((dir / kView3dFile).string(), w.images.view3d_jpg);
    if (!w.images.note.empty()) write_file_atomic((dir / kImageNoteFile).string(), w.images.note);
  } catch (const std::exception& e) {
    add_error(w.score, std::string("write: ") + e.what());
  }
}

// Scores may carry text from the scene files or exception messages: keep
// them valid UTF-8 so that metrics.json can always be written.
void make_text_valid(SceneScore& s) {
  for (std::string* t : {&s.id, &s.error, &s.fruit, &s.lighting, &s.status, &s.plausibility.reason})
    *t = utf8_or_escaped(*t);
  for (auto& e : s.estimators) {
    e.name = utf8_or_escaped(e.name);
    e.error = utf8_or_escaped(e.error);
  }
  for (auto& [k, v] : s.timings_ms) k = utf8_or_escaped(k);
}

// Whether the finished scene gets a card in the report: the sample, and the
// failures while they are among the worst `report_failure_cards` so far.
bool takes_card(const SceneScore& s, const BenchOptions& opt, int dataset_scenes, WorstFailures& worst) {
  if (!opt.report) return false;
  const bool sample = in_report_sample(s.id, dataset_scenes, opt.report_sample);
  double badness = 0;
  if (failure_reason(s, &badness).empty()) return sample;
  const WorstFailures::Offer o = worst.offer(badness, s.id);
  if (o.evicted && !in_report_sample(*o.evicted, dataset_scenes, opt.report_sample))
    remove_scene_images(*o.evicted, opt);
  return sample || o.kept;
}

// The calling thread's part of one scene (VTK: push simulation, 3D view),
// then everything but the score is freed.
void finish_scene(Work& w, const BenchOptions& opt, const metrics::PushSimulator& sim, int dataset_scenes,
                  WorstFailures& worst, BenchTimes& times) {
  if (w.scene && w.score.scored && w.score.error.empty()) {
    auto t0 = Clock::now();
    try {
      metrics::SimulatedPush detail;
      w.score.push_outcome = metrics::push_outcome(w.result, *w.scene, sim, &detail);
      if (w.score.push_outcome && w.result.push) w.score.push_sim = detail;
    } catch (const std::exception& e) {  // e.g. a push_model the simulator cannot read
      w.score.push_outcome.reset();
      add_error(w.score, std::string("push simulation: ") + e.what());
    }
    times.push_sim += seconds_since(t0);
  }
  // A failed scene is listed with its reason and left out of the summary.
  if (!w.score.error.empty()) w.score.scored = false;
  make_text_valid(w.score);
  const bool card = w.want_images && takes_card(w.score, opt, dataset_scenes, worst);
  if (card && w.frame && w.ran) {
    auto t0 = Clock::now();
    try {
      w.images.view3d_jpg = render_view3d_jpeg(*w.frame, w.result, w.scene->branches);
    } catch (const std::exception& e) {
      w.images.note += std::string(w.images.note.empty() ? "" : "; ") + "3D view: " + e.what();
    }
    times.view3d += seconds_since(t0);
  }
  if (card && w.scene) write_scene_images(w, opt);
  w.scene.reset();
  w.frame.reset();
  w.result = PipelineResult{};
  w.images = SceneImages{};
}

std::vector<Estimator> make_estimators(const BenchOptions& opt, const EstimatorFactory& make) {
  if (!make) throw std::invalid_argument("run_bench: no estimator factory");
  std::vector<Estimator> est;
  auto main_est = make(opt.config);  // may fall back (see RunConfig::completion)
  const std::string main_name = main_est ? main_est->name() : opt.config.completion;
  est.push_back({main_name, std::move(main_est)});
  for (const auto& name : opt.also_completion) {
    bool dup = false;
    for (const auto& e : est) dup = dup || e.name == name;
    if (dup) continue;
    RunConfig c = opt.config;
    c.completion = name;
    c.completion_requested = true;
    est.push_back({name, make(c)});
  }
  for (const auto& e : est)
    if (!e.impl) throw InputError("--also-completion", "no estimator named `" + e.name + "`");
  return est;
}

// The parallel stage and the calling thread's VTK work over all scenes:
// workers push finished scenes on a queue, this thread finishes them in the
// order they arrive. A worker waits while `max_in_flight` scenes are loaded
// and not yet finished, so memory does not grow when the VTK work is the
// slower side.
void run_scenes(std::vector<Work>& work, const BenchOptions& opt, const std::vector<Estimator>& est,
                const metrics::PushSimulator& push_sim, int dataset_scenes, BenchTimes& times) {
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  const size_t max_in_flight = size_t(2 * jobs + 2);
  std::mutex mu;
  std::condition_variable cv_ready, cv_room;
  std::deque<size_t> ready;
  size_t in_flight = 0;
  bool all_done = false;
  std::exception_ptr worker_error;
  Progress progress("bench", int(work.size()), opt.progress);
  size_t finished = 0;
  WorstFailures worst(opt.report_failure_cards);

  const auto t_par = Clock::now();
  if (jobs == 1) {
    // One scene at a time and nothing beside it: the pipeline's stage
    // timings are then its own, not shared with the VTK work of the scene
    // before (README, "Speed").
    for (Work& w : work) {
      process_scene(w, opt, est, dataset_scenes);
      finish_scene(w, opt, push_sim, dataset_scenes, worst, times);
      if (++finished % kTrimEveryScenes == 0) release_free_heap_pages();
      progress.tick();
    }
    times.parallel_wall = seconds_since(t_par);
    progress.finish();
    return;
  }
  std::thread worker([&] {
    try {
      tbb::task_arena arena(jobs);
      arena.execute([&] {
        tbb::parallel_for(size_t(0), work.size(), [&](size_t i) {
          {
            std::unique_lock<std::mutex> lock(mu);
            cv_room.wait(lock, [&] { return in_flight < max_in_flight; });
            ++in_flight;
          }
          process_scene(work[i], opt, est, dataset_scenes);
          std::lock_guard<std::mutex> lock(mu);
          ready.push_back(i);
          cv_ready.notify_one();
        });
      });
    } catch (...) {
      worker_error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mu);
    all_done = true;
    cv_ready.notify_one();
  });
  while (true) {
    size_t i;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv_ready.wait(lock, [&] { return !ready.empty() || all_done; });
      if (ready.empty()) break;
      i = ready.front();
      ready.pop_front();
    }
    finish_scene(work[i], opt, push_sim, dataset_scenes, worst, times);
    if (++finished % kTrimEveryScenes == 0) release_free_heap_pages();
    {
      std::lock_guard<std::mutex> lock(mu);
      --in_flight;
    }
    cv_room.notify_all();
    progress.tick();
  }
  worker.join();
  times.parallel_wall = seconds_since(t_par);
  progress.finish();
  if (worker_error) std::rethrow_exception(worker_error);
}

// Sums the workers' per-scene seconds into the time split and moves the
// scores (sorted by id) out of the work items.
void collect_scenes(std::vector<Work>& work, BenchRun& run) {
  for (auto& w : work) {
    run.times.load_cpu += w.load_s;
    run.times.pipeline_cpu += w.pipe_s;
    run.times.pipeline_alt_cpu += w.alt_s;
    run.times.metrics_cpu += w.metrics_s;
    run.times.write_cpu += w.write_s;
    run.times.overlay_cpu += w.overlay_s;
    run.scenes.push_back(std::move(w.score));
  }
  work.clear();
}

// The scenes of this run (all, or one shard's slice) and the shard record.
std::vector<BenchScene> scenes_of_run(const BenchOptions& opt, BenchMeta& meta, int& dataset_scenes) {
  std::vector<BenchScene> all = list_bench_scenes(opt.scenes_dir);
  dataset_scenes = int(all.size());
  if (opt.shard_count <= 0) return all;
  if (opt.shard_index < 1 || opt.shard_index > opt.shard_count)
    throw InputError("--shard", "shard " + std::to_string(opt.shard_index) + "/" + std::to_string(opt.shard_count) +
                                    " is not a valid shard");
  ShardInfo sh;
  sh.index = opt.shard_index;
  sh.count = opt.shard_count;
  sh.dataset_scenes = dataset_scenes;
  sh.dataset_fingerprint = dataset_fingerprint(all);
  meta.shard = sh;
  return shard_slice(all, opt.shard_index, opt.shard_count);
}

}  // namespace

const char* to_string(TargetMode m) { return m == TargetMode::Oracle ? "oracle" : "auto"; }

BenchRun run_bench(const BenchOptions& opt, const EstimatorFactory& make_estimator,
                   const metrics::PushSimulator& push_sim) {
  const auto t_start = Clock::now();
  BenchMeta meta = bench_meta(opt);
  int dataset_scenes = 0;
  const std::vector<BenchScene> scenes = scenes_of_run(opt, meta, dataset_scenes);
  const std::vector<Estimator> est = make_estimators(opt, make_estimator);
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) throw InputError(opt.out_dir, "cannot create the output directory: " + ec.message());
  remove_orphaned_temp_files(opt.out_dir);

  std::vector<Work> work(scenes.size());
  for (size_t i = 0; i < scenes.size(); ++i) work[i].entry = scenes[i];
  BenchRun run;
  run.scenes_dir = opt.scenes_dir;
  run.completion = opt.config.completion;
  run_scenes(work, opt, est, push_sim, dataset_scenes, run.times);
  collect_scenes(work, run);
  run.summary = summarize(run.scenes);

  BenchFiles files;
  files.out_dir = opt.out_dir;
  files.scenes = &run.scenes;
  files.image_dirs.assign(run.scenes.size(), opt.out_dir);
  files.summary = run.summary;
  files.meta = meta;
  files.dataset_scenes = dataset_scenes;
  files.report_sample = opt.report_sample;
  files.report_failure_cards = opt.report_failure_cards;
  files.report = opt.report;
  run.report_path = write_bench_files(files, [&](const OutputTimes& t) {
    run.times.charts = t.charts;
    run.times.report_html = t.report_html;
    run.times.outputs = t.metrics_files;
    run.times.wall_total = seconds_since(t_start);
    return time_split(run.times);
  });
  return run;
}

}  // namespace pushview
