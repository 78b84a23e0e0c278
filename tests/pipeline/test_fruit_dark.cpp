// A fruit in an underexposed frame reads darker than every profile's value
// floor: when the search finds no fruit, or none at a named pixel, it runs
// once more with the floors divided by the gain that the value
// normalisation would brighten the frame by (fruit.dark_search,
// docs/method.md, "Dark frames").
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// A ripe orange before leaves, a branch across its upper part, the whole
// frame at 8 % of its exposure (about -3.6 EV): the orange's value is 10-18,
// under the orange profile's floor of 20.
Rendered dark_orange(const Intrinsics& K, double z) {
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{50, 140, 90};
  s.background_z = z + 0.8;
  const Eigen::Vector3d c = backproject(K, 0.5 * K.width, 0.5 * K.height, z);
  s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, cv::Vec3b{20, 110, 230}});
  s.cylinders.push_back({c + Eigen::Vector3d(-0.2, -0.02, -0.06), c + Eigen::Vector3d(0.2, -0.02, -0.06), 0.008,
                         cv::Vec3b{62, 78, 96}});
  Rendered r = render(s);
  r.frame.bgr.convertTo(r.frame.bgr, CV_8UC3, 0.08);
  return r;
}

}  // namespace

TEST_CASE("a fruit in an underexposed frame is found with the value floors scaled, at a named pixel and without one; "
          "no_fruit with the profiles' floors",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const Rendered r = dark_orange(K, 0.9);
  const cv::Mat fruit = r.ids == 0;
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  double v_max = 0;
  cv::Mat v;
  cv::extractChannel(hsv, v, 2);
  cv::minMaxLoc(v, nullptr, &v_max, nullptr, nullptr, fruit);
  REQUIRE(v_max < PipelineConfig{}.fruit.orange.val_min);
  const EllipseCompletion ellipse(PipelineConfig{}.ellipse);
  for (const bool named : {true, false}) {
    PipelineConfig cfg;
    if (named) cfg.target_px = Eigen::Vector2d(319.5, 250);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(res.fruit->type == FruitType::Orange);
    CHECK(iou(res.fruit->mask_visible, fruit) >= 0.8);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.15);
    cfg.fruit.dark_search = false;
    CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  }
}

TEST_CASE("the same orange exposed normally is found without the dark search", "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  Rendered r = dark_orange(K, 0.9);
  r.frame.bgr.convertTo(r.frame.bgr, CV_8UC3, 1 / 0.08);
  PipelineConfig cfg;
  cfg.fruit.dark_search = false;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(res.fruit);
  CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.8);
}
