// A fruit found at the named pixel (docs/method.md), on a rendered tree
// (benchmarks/scenes/lemon_sunny_02): the named lemon's centre shows a
// branch across it whose light-brown bark falls in the orange window, a
// strip about seven times as long as it is wide. The strip comes after the
// fruits of the window's search and the depth sphere at the pixel
// (fruit.request_strip_elongation), so the lemon behind it is the target;
// with the key at 0 the strip holds the pixel and is taken.
#include <catch2/catch.hpp>

#include "dataset/run_io.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"

using namespace pushview;

namespace {

// The contract's target hit: the result's visible mask overlaps the
// target's visible mask by more pixels than any other fruit's, and by one.
bool target_hit(const Scene& scene, const cv::Mat& visible) {
  int target = 0, other = 0;
  for (const SceneFruit& f : scene.fruits) {
    const int o = cv::countNonZero(visible & f.mask_visible);
    (f.target ? target : other) = std::max(f.target ? target : other, o);
  }
  return target > 0 && target > other;
}

}  // namespace

TEST_CASE("a thin strip of fruit-coloured bark at the named pixel comes after the fruit behind it",
          "[fruit][target][request]") {
  const Scene scene = load_scene(std::string(PUSHVIEW_SCENES_DIR) + "/lemon_sunny_02", true);
  const Frame f = frame_from_scene(scene);
  const SceneFruit* t = scene.target();
  REQUIRE(t != nullptr);
  PipelineConfig cfg;
  cfg.target_px = project_px(f.K, t->center_m);
  const EllipseCompletion ellipse;
  const PipelineResult named = run_pipeline(f, cfg, ellipse);
  REQUIRE(named.fruit.has_value());
  CHECK(target_hit(scene, named.fruit->mask_visible));
  // The lemon hangs at 1.41 m, the branch across it at 1.19 m.
  CHECK(named.fruit->visible_depth_m > 1.3);
  cfg.fruit.request_strip_elongation = 0;  // the former order
  const PipelineResult strip_first = run_pipeline(f, cfg, ellipse);
  REQUIRE(strip_first.fruit.has_value());
  CHECK_FALSE(target_hit(scene, strip_first.fruit->mask_visible));
  CHECK(strip_first.fruit->visible_depth_m < 1.25);
}
