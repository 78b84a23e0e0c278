// A ripe fruit without any depth reading (nearer than a time-of-flight
// camera's 0.5 m, outside its depth field of view): when the search with
// depth finds nothing, the fruit is taken at the depth its size gives
// (fruit.depthless_fallback, docs/method.md "Fruit without depth").
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

Rendered without_depth(const cv::Vec3b& colour, const Intrinsics& K, double z) {
  RayScene s;
  s.K = K;
  s.background_z = 1.5;
  s.ellipsoids.push_back({backproject(K, 0.5 * K.width, 0.5 * K.height, z), {0.037, 0.037, 0.037}, colour});
  Rendered r = render(s);
  r.frame.depth_m.setTo(0);  // the whole frame nearer than the sensor's range
  return r;
}

}  // namespace

TEST_CASE("a red apple without depth is found at the depth its size gives; off, or green, it is not", "[fruit][depth]") {
  const Intrinsics K = centred_camera(240, 240, 917);
  const Rendered r = without_depth(cv::Vec3b{40, 30, 185}, K, 0.45);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  for (const bool named : {false, true}) {
    PipelineConfig c = cfg;
    if (named) c.target_px = Eigen::Vector2d(120, 118);
    const PipelineResult res = run_pipeline(r.frame, c, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.9);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.10);
    CHECK(std::abs(res.fruit->center_m.z() - 0.45) <= 0.05);
  }
  cfg.fruit.depthless_fallback = false;
  CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  // A green window needs the depth's shape evidence (leaves share its hue).
  PipelineConfig green;
  const Rendered g = without_depth(cv::Vec3b{40, 150, 90}, K, 0.45);
  const PipelineResult res = run_pipeline(g.frame, green, ellipse);
  CHECK((res.status == Status::NoFruit || cv::countNonZero(res.fruit->mask_visible & (g.ids == 0)) == 0));
}
