// Sec. IV-A for golden and yellow apple cultivars: their hue lies between
// the apple's red window and its green one (and across the lemon's), so
// with the apple type requested the yellow window (fruit.apple_yellow) is
// searched as a ripe colour; a flat thing of that colour (bark, a dry leaf)
// is not fruit by its depth (docs/method.md, "Later additions").
#include <cmath>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kGoldenApple{40, 105, 180};  // OpenCV hue 14: above the red window, below the green
const cv::Vec3b kLeafGreen{50, 140, 90};

int hue_of(const cv::Vec3b& bgr) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  return hsv.at<cv::Vec3b>(0, 0)[0];
}

RayScene golden_scene(const Intrinsics& K) {
  RayScene s;
  s.K = K;
  s.background = kLeafGreen;
  s.background_z = 1.9;
  s.ellipsoids.push_back({backproject(K, 0.5 * K.width, 0.48 * K.height, 0.7), {0.036, 0.036, 0.036}, kGoldenApple});
  return s;
}

}  // namespace

TEST_CASE("a golden apple between the red and the green windows is found when apples are requested", "[fruit][colour]") {
  const FruitSegmentationConfig defaults;
  const int h = hue_of(kGoldenApple);
  REQUIRE(h > defaults.apple.hue_hi);
  REQUIRE(h < defaults.apple_green.hue_lo);
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(240, 240, 917)}) {
    const Rendered r = render(golden_scene(K));
    PipelineConfig cfg;
    cfg.fruit_type = FruitType::Apple;
    const EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    INFO(K.width << "x" << K.height << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(res.fruit->type == FruitType::Apple);
    CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.9);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.072) / 0.072 <= 0.10);
    // The red and green windows alone miss it.
    cfg.fruit.yellow_cultivars = false;
    const PipelineResult off = run_pipeline(r.frame, cfg, ellipse);
    CHECK((off.status == Status::NoFruit || cv::countNonZero(off.fruit->mask_visible & (r.ids == 0)) == 0));
  }
}

TEST_CASE("a flat disc of the golden apple's colour is not an apple", "[fruit][colour][decoy]") {
  RayScene s = golden_scene(centred_camera(640, 480, 615));
  s.ellipsoids[0].radii = {0.036, 0.036, 0.002};
  const Rendered r = render(s);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  FruitSegmentationConfig cfg;
  CHECK(segment_fruit_candidates(hsv, r.frame.depth_m, s.K, cfg, FruitType::Apple, 64).empty());
  // The sphere is found by the same search.
  const Rendered ball = render(golden_scene(s.K));
  cv::cvtColor(ball.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  CHECK(segment_fruit_candidates(hsv, ball.frame.depth_m, s.K, cfg, FruitType::Apple, 64).size() == 1);
}
