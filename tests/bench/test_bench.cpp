// pushview bench end to end on a tiny dataset written by the test: two
// drawn scenes and one broken scene directory; checks the output files,
// the summary names, failure recording, --also-completion and that the
// report is self-contained.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/bench.hpp"
#include "bench_fixture.hpp"
#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"
#include "core/camera.hpp"

using namespace pushview;
namespace fs = std::filesystem;

using namespace pushview::testing;

namespace {

// Each test case its own directory: ctest runs them in parallel.
fs::path make_dataset(const std::string& name = "pushview_test_bench") {
  const fs::path root = fs::temp_directory_path() / name;
  fs::remove_all(root);
  save_scene(drawn_scene("a_orange", 0), (root / "scenes" / "a_orange").string());
  save_scene(drawn_scene("b_orange", 20), (root / "scenes" / "b_orange").string());
  fs::create_directories(root / "scenes" / "c_broken");
  std::ofstream(root / "scenes" / "c_broken" / "scene.json") << "{not json";
  fs::create_directories(root / "scenes" / "not_a_scene");  // no scene.json: skipped
  return root;
}

}  // namespace

TEST_CASE("bench runs every scene, records failures and writes the outputs", "[bench]") {
  const fs::path root = make_dataset();
  BenchOptions opt;
  opt.scenes_dir = (root / "scenes").string();
  opt.out_dir = (root / "out").string();
  opt.jobs = 2;
  opt.progress = false;
  opt.config.completion = "ellipse";  // the main estimator, named explicitly (the default is unet)
  opt.also_completion = {"other"};
  EstimatorFactory make = [](const RunConfig& c) { return std::make_shared<VisibleOnly>(c.completion); };
  int sim_calls = 0;
  metrics::PushSimulator sim = [&](const Scene&, const Eigen::Vector3d&, const Eigen::Vector3d&, double) {
    ++sim_calls;
    return metrics::SimulatedPush{0.5, 0.8};
  };
  const BenchRun run = run_bench(opt, make, sim);

  REQUIRE(run.scenes.size() == 3);
  CHECK(run.summary.scenes == 2);
  CHECK(run.scenes[2].id == "c_broken");
  CHECK_FALSE(run.scenes[2].scored);
  CHECK(run.scenes[2].error.find("scene.json") != std::string::npos);
  for (int i = 0; i < 2; ++i) {
    const SceneScore& s = run.scenes[i];
    INFO(s.id << " " << s.error << " " << s.status);
    CHECK(s.scored);
    CHECK(s.fruit == "orange");
    REQUIRE(s.estimators.size() == 2);
    CHECK(s.estimators[0].name == "ellipse");
    CHECK(s.estimators[1].name == "other");
    CHECK(s.lines.branches == 1);
    CHECK(s.plausibility.applies);
    if (s.status != "error") CHECK(fs::exists(root / "out" / s.id / "result.json"));
  }
  CHECK(sim_calls == 0);  // no scene has a push_model

  const std::string metrics_text = slurp(root / "out" / "metrics.json");
  const auto j = nlohmann::ordered_json::parse(metrics_text);
  // per_scene is written scene by scene; the file is still what one dump
  // of the whole value gives.
  CHECK(j.dump(2) + "\n" == metrics_text);
  const auto& sum = j.at("summary");
  CHECK(sum.size() == 9);
  for (const char* k : {"completion_iou", "hidden_iou", "line_recall", "line_precision", "push_plausibility",
                        "target_hit_rate", "size_mape", "push_outcome", "scenes"})
    CHECK(sum.contains(k));
  CHECK(sum["scenes"] == 2);
  CHECK(sum["push_outcome"].is_null());
  // Each summary figure with a value has its bootstrap interval around it.
  const auto& ci = j.at("summary_ci95");
  CHECK_FALSE(ci.contains("push_outcome"));
  REQUIRE(ci.contains("completion_iou"));
  CHECK(ci["completion_iou"][0].get<double>() <= sum["completion_iou"].get<double>() + 5e-4);
  CHECK(ci["completion_iou"][1].get<double>() >= sum["completion_iou"].get<double>() - 5e-4);
  CHECK(j["scenes_failed"] == 1);
  CHECK(j["per_scene"].size() == 3);
  CHECK(j["estimators"].size() == 2);
  CHECK(j.contains("config"));
  CHECK(j["versions"].contains("opencv"));
  CHECK(j["machine"].contains("cpu_model"));
  CHECK(j["time_split_s"].contains("total_pipeline"));
  CHECK(j["time_split_s"].contains("total_rendering"));

  const std::string csv = slurp(root / "out" / "metrics.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 4);
  CHECK(csv.find("other_completion_iou") != std::string::npos);

  const std::string html = slurp(root / "out" / "report.html");
  CHECK(html.find("<h2 id=\"failures\">") != std::string::npos);
  CHECK(html.find("c_broken") != std::string::npos);
  CHECK(html.find("side by side") != std::string::npos);
  CHECK(html.find("<span class=\"ci\">95% CI ") != std::string::npos);  // the headline's bootstrap intervals
  CHECK(html.find("data:image/jpeg;base64,") != std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("href=\"http") == std::string::npos);
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(root / "out"))
    CHECK(e.path().filename().string().find("tmp") == std::string::npos);
}

TEST_CASE("bench on a missing dataset is an input error", "[bench]") {
  BenchOptions opt;
  opt.scenes_dir = "/nonexistent/scenes";
  opt.out_dir = (fs::temp_directory_path() / "pushview_test_bench_missing").string();
  opt.progress = false;
  EstimatorFactory make = [](const RunConfig& c) { return std::make_shared<VisibleOnly>(c.completion); };
  CHECK_THROWS_AS(run_bench(opt, make, nullptr), InputError);
}

// One job runs the scenes one at a time on the calling thread (its stage
// timings are then the pipeline's alone); the scores are those of two jobs.
TEST_CASE("bench with one job scores every scene as two jobs do, failures included", "[bench]") {
  const fs::path root = make_dataset("pushview_test_bench_jobs");
  EstimatorFactory make = [](const RunConfig& c) { return std::make_shared<VisibleOnly>(c.completion); };
  auto run_with = [&](int jobs) {
    BenchOptions opt;
    opt.scenes_dir = (root / "scenes").string();
    opt.out_dir = (root / ("out_jobs" + std::to_string(jobs))).string();
    opt.jobs = jobs;
    opt.progress = false;
    opt.config.completion = "ellipse";
    return run_bench(opt, make, nullptr);
  };
  const BenchRun one = run_with(1), two = run_with(2);
  REQUIRE(one.scenes.size() == 3);
  REQUIRE(two.scenes.size() == 3);
  CHECK(one.summary.scenes == 2);
  for (size_t i = 0; i < 3; ++i) {
    INFO(one.scenes[i].id);
    CHECK(one.scenes[i].id == two.scenes[i].id);
    CHECK(one.scenes[i].scored == two.scenes[i].scored);
    CHECK(one.scenes[i].status == two.scenes[i].status);
    CHECK(one.scenes[i].completion_iou == two.scenes[i].completion_iou);
    CHECK(one.scenes[i].lines.recalled == two.scenes[i].lines.recalled);
  }
  for (const std::string& name : summary_metric_names())
    CHECK(summary_value(one.summary, name) == summary_value(two.summary, name));
  CHECK(fs::exists(root / "out_jobs1" / "metrics.json"));
}
