// The depth sphere at a named pixel (fruit_at_pixel.hpp) on a rendered tree
// whose stereo depth fattens near objects (sim::DepthModel::fatten_px): the
// first sphere accepted there is a cap inside the apple, and the concentric
// sphere that explains its readings and more replaces it
// (RequestSphereConfig::concentric_radii; docs/method.md, "A fruit found at
// the named pixel").
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "dataset/run_io.hpp"
#include "pipeline/fruit_at_pixel.hpp"
#include "sim/synth.hpp"

using namespace pushview;

TEST_CASE("with fattened stereo depth, the sphere at the named pixel is the apple, not a cap inside it",
          "[fruit][target][sim]") {
  // `pushview synth --count 30 --seed 9500 --depth-fattening 2`, its first scene.
  sim::SynthParams p;
  p.fruit = "apple";
  p.lighting = "sunny";
  p.level = "high";
  p.seed = 9500;
  for (const double fatten : {0.0, 2.0}) {
    p.depth_fatten_px = fatten;
    const Scene scene = sim::synthesize(p, "apple_sunny_01");
    const Frame f = frame_from_scene(scene);
    cv::Mat hsv;
    cv::cvtColor(f.bgr, hsv, cv::COLOR_BGR2HSV);
    const SceneFruit* target = nullptr;
    for (const SceneFruit& fr : scene.fruits)
      if (fr.target) target = &fr;
    REQUIRE(target != nullptr);
    const Eigen::Vector2d px = project_px(f.K, target->center_m);
    auto recall = [&](const PipelineConfig& cfg) {
      const std::optional<FruitBlob> b =
          fruit_sphere_at(hsv, f.depth_m, f.K, cfg.fruit, std::nullopt, {px.x(), px.y()});
      return b ? cv::countNonZero(b->mask & target->mask_visible) / double(cv::countNonZero(target->mask_visible))
               : 0.0;
    };
    INFO("fattening " << fatten << " px");
    PipelineConfig cfg;
    CHECK(recall(cfg) > 0.6);
    cfg.fruit.request_sphere.concentric_radii = 0;
    if (fatten > 0) CHECK(recall(cfg) < 0.45);  // the cap: a 20 mm sphere in a 33 mm apple
    else CHECK(recall(cfg) > 0.6);
  }
}
