// Per-stage and whole-pipeline timings on 640x480 RGB-D frames, on one
// thread (cv::setNumThreads(1); run under `taskset -c 0` for one core).
//   build/bench_pipeline [--scenes DIR] [google-benchmark flags]
// Frames: an analytic scene (fruit behind two branches, foliage background)
// and, with --scenes, the first scenes of a pushview-scene/1 dataset.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/process_tuning.hpp"
#include "dataset/run_io.hpp"
#include "pcl_lines/ransac_lines.hpp"
#include "pipeline/branch_depth.hpp"
#include "pipeline/branch_segmentation.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_at_pixel.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/hough3d.hpp"
#include "pipeline/line_decision.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/push_action.hpp"
#include "pipeline/roi.hpp"
#include "pipeline/view_gradient.hpp"
#include "support/raycast.hpp"

using namespace pushview;

namespace {

Frame analytic_frame() {
  test::RayScene s;
  s.background_z = 1.4;
  s.ellipsoids.push_back({{0.02, -0.01, 0.62}, {0.038, 0.038, 0.036}, {20, 130, 240}});
  s.cylinders.push_back({{-0.25, 0.0, 0.55}, {0.25, 0.02, 0.56}, 0.011, {62, 78, 96}});
  s.cylinders.push_back({{-0.05, -0.30, 0.70}, {0.10, 0.25, 0.68}, 0.014, {62, 78, 96}});
  test::Rendered r = test::render(s);
  // Foliage texture in the background so segmentation sees clutter.
  cv::Mat noise(r.frame.bgr.size(), CV_8UC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(18));
  cv::add(r.frame.bgr, noise, r.frame.bgr, r.ids < 0);
  return r.frame;
}

struct Named {
  std::string name;
  Frame frame;
};

std::vector<Named>& frames() {
  static std::vector<Named> f;
  return f;
}

void bm_pipeline(benchmark::State& st, const Frame* f) {
  PipelineConfig cfg;
  EllipseCompletion est(cfg.ellipse);
  for (auto _ : st) benchmark::DoNotOptimize(run_pipeline(*f, cfg, est));
}

// The stages one by one, with the same inputs the pipeline gives them.
void bm_stage(benchmark::State& st, const Frame* f, int stage) {
  PipelineConfig cfg;
  EllipseCompletion est(cfg.ellipse);
  cv::Mat hsv;
  cv::cvtColor(f->bgr, hsv, cv::COLOR_BGR2HSV);
  const auto blob = segment_target_fruit(hsv, f->depth_m, f->K, cfg.fruit, std::nullopt);
  if (!blob) {
    st.SkipWithError("no fruit in this frame");
    return;
  }
  const double prior = profile_for(cfg.fruit, blob->type).diameter_m * f->K.fx / blob->depth_median_m;
  const cv::Rect roi = choose_roi(blob->bbox, prior, cfg.roi);
  CompletionInput cin;
  cin.visible_mask = crop_roi(blob->mask, roi);
  cin.depth_m = crop_roi(f->depth_m, roi);
  cin.occluder_mask = cv::Mat::zeros(roi.size(), CV_8UC1);
  cin.expected_diameter_px = prior;
  const CompletionOutput cout = est.complete(cin);
  // The pipeline's branch mask: colour beside depth ridges (branch_depth.hpp).
  auto branch_mask = [&] {
    const cv::Mat z = depth_for_branches(f->depth_m, cfg.branch_depth);
    return segment_branches_fused(f->bgr, f->depth_m, z, blob->mask, f->K, 2.0, cfg.colour_constancy, cfg.branch,
                                  cfg.branch_depth);
  };
  const cv::Mat branch = branch_mask();
  const cv::Mat depth_lines = depth_for_branches(f->depth_m, cfg.branch_depth);
  const auto segs2d = detect_segments_2d(branch, cfg.hough2d);
  const auto lines = detect_segments_3d(segs2d, branch, depth_lines, f->K, cfg.hough3d);
  const PipelineResult full = run_pipeline(*f, cfg, est);
  for (auto _ : st) {
    switch (stage) {
      case 0: { cv::Mat h; cv::cvtColor(f->bgr, h, cv::COLOR_BGR2HSV); benchmark::DoNotOptimize(h.data); break; }
      case 1: benchmark::DoNotOptimize(segment_target_fruit(hsv, f->depth_m, f->K, cfg.fruit, std::nullopt)); break;
      case 2: benchmark::DoNotOptimize(est.complete(cin)); break;
      case 3: benchmark::DoNotOptimize(view_gradient(cin.visible_mask, cout.full_mask, cfg.view_gradient)); break;
      case 4: benchmark::DoNotOptimize(branch_mask()); break;
      case 5: benchmark::DoNotOptimize(detect_segments_2d(branch, cfg.hough2d)); break;
      case 6: benchmark::DoNotOptimize(detect_segments_3d(segs2d, branch, depth_lines, f->K, cfg.hough3d)); break;
      case 7: {
        auto l = lines;
        if (full.fruit) {
          const int best = decide_push_line(l, full.fruit->frustum, full.fruit->view_gradient, f->K, cfg.line_decision);
          if (best >= 0)
            benchmark::DoNotOptimize(plan_push(l[best], best, full.fruit->frustum, full.fruit->view_gradient, 0.07, f->K, cfg.push));
        }
        break;
      }
      case 8: benchmark::DoNotOptimize(RansacLines(cfg.ransac).detect(segs2d, branch, depth_lines, f->K)); break;
      case 9: {  // the depth sphere at the image centre (target.centre_sphere, its own floors)
        const cv::Point2d centre(0.5 * (f->bgr.cols - 1), 0.5 * (f->bgr.rows - 1));
        benchmark::DoNotOptimize(
            fruit_sphere_at(hsv, f->depth_m, f->K, centre_sphere_config(cfg.fruit, cfg.target), std::nullopt, centre));
        break;
      }
    }
  }
}

const char* kStages[] = {"hsv", "fruit_segmentation", "completion_ellipse", "view_gradient",
                         "branch_segmentation", "hough2d", "hough3d", "line_decision_push",
                         "ransac_lines",   // the RANSAC baseline beside hough3d (src/pcl_lines)
                         "centre_sphere"};  // fruit_at_pixel.hpp at the image centre

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  keep_large_buffers_in_heap();  // as the pushview CLI does (eval/process_tuning.hpp)
  std::string scenes;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scenes") == 0 && i + 1 < argc) scenes = argv[++i];
    else rest.push_back(argv[i]);
  }
  frames().push_back({"analytic", analytic_frame()});
  if (!scenes.empty()) {
    std::vector<std::string> dirs;
    for (const auto& e : std::filesystem::directory_iterator(scenes))
      if (std::filesystem::exists(e.path() / "scene.json")) dirs.push_back(e.path().string());
    std::sort(dirs.begin(), dirs.end());
    for (size_t i = 0; i < dirs.size() && i < 3; ++i)
      frames().push_back({std::filesystem::path(dirs[i]).filename().string(), load_scene_frame(dirs[i])});
  }
  for (const auto& f : frames()) {
    benchmark::RegisterBenchmark(("pipeline/" + f.name).c_str(), bm_pipeline, &f.frame)->Unit(benchmark::kMillisecond);
    for (int s = 0; s < 10; ++s)
      benchmark::RegisterBenchmark(("stage/" + std::string(kStages[s]) + "/" + f.name).c_str(), bm_stage, &f.frame, s)
          ->Unit(benchmark::kMillisecond);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
