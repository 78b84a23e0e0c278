// Sec. IV-A on a rendered tree: a green apple whose front leaves hide
// (benchmarks/scenes/apple_sunny_02) is a fruit candidate through its
// normals' votes (FruitShapeConfig::vote_seeds), and is none without them.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "dataset/run_io.hpp"
#include "dataset/scene_io.hpp"
#include "pipeline/fruit_segmentation.hpp"

using namespace pushview;

namespace {

// Whether a candidate hits the scene's target by the contract's rule: more
// overlap with its visible mask than with any other fruit's, and some.
bool target_found(const Scene& scene, const std::vector<FruitBlob>& candidates) {
  for (const FruitBlob& b : candidates) {
    int target = 0, other = 0;
    for (const SceneFruit& f : scene.fruits) {
      const int o = cv::countNonZero(b.mask & f.mask_visible);
      (f.target ? target : other) = std::max(f.target ? target : other, o);
    }
    if (target > 0 && target > other) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("a green apple whose front leaves hide is found by its normals' votes on a rendered tree",
          "[fruit][green][votes]") {
  const std::string dir = std::string(PUSHVIEW_SCENES_DIR) + "/apple_sunny_02";
  const Scene scene = load_scene(dir, true);
  const Frame f = frame_from_scene(scene);
  cv::Mat hsv;
  cv::cvtColor(f.bgr, hsv, cv::COLOR_BGR2HSV);
  PipelineConfig cfg;
  CHECK(target_found(scene, segment_fruit_candidates(hsv, f.depth_m, f.K, cfg.fruit, std::nullopt, 64)));
  cfg.fruit.shape.vote_seeds = false;
  CHECK_FALSE(target_found(scene, segment_fruit_candidates(hsv, f.depth_m, f.K, cfg.fruit, std::nullopt, 64)));
}
