// Sec. IV-A for a green-window fruit of its own hue: a yellow-green fruit
// among leaves is a smaller mode of the window's hue histogram
// (secondary_hue_bands, FruitShapeConfig::hue_modes), and far away its
// depth sphere is judged against the stereo noise at its depth
// (FruitShapeConfig::rms_noise_per_m2), not against 0.15 radii alone.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kYellowGreen{40, 180, 150};  // OpenCV hue ~36: an unripe lemon, a golden apple
const cv::Vec3b kLeaf{60, 110, 70};          // hue ~54: the leaves', RayScene's background

cv::Mat hsv_of(const cv::Mat& bgr) {
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

int hue_of(const cv::Vec3b& bgr) { return hsv_of(cv::Mat(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]))).at<cv::Vec3b>(0, 0)[0]; }

}  // namespace

TEST_CASE("the smaller hue mode of the green window is a band of its own, the leaves' peak is not", "[fruit][colour][green]") {
  cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(kLeaf[0], kLeaf[1], kLeaf[2]));
  cv::circle(bgr, {160, 120}, 15, cv::Scalar(kYellowGreen[0], kYellowGreen[1], kYellowGreen[2]), cv::FILLED);
  const FruitSegmentationConfig cfg;
  const auto bands = secondary_hue_bands(hsv_of(bgr), cfg.apple_green, cfg);
  REQUIRE(bands.size() == 1);
  const int fruit = hue_of(kYellowGreen), leaf = hue_of(kLeaf);
  CHECK(bands[0].lo <= fruit);
  CHECK(bands[0].hi >= fruit);
  CHECK(bands[0].hi < leaf);
  // One colour: no second mode.
  const cv::Mat plain(240, 320, CV_8UC3, cv::Scalar(kLeaf[0], kLeaf[1], kLeaf[2]));
  CHECK(secondary_hue_bands(hsv_of(plain), cfg.apple_green, cfg).empty());
}

TEST_CASE("a far yellow-green fruit among leaves under stereo depth noise is a candidate", "[fruit][colour][green][far]") {
  std::mt19937 rng(5);
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(1920, 1080, 917)}) {
    RayScene s;
    s.K = K;
    s.background_z = 2.6;
    const Eigen::Vector3d c = backproject(K, 0.45 * K.width, 0.5 * K.height, 1.5);
    s.ellipsoids.push_back({c, {0.034, 0.034, 0.034}, kYellowGreen});
    // Leaves of the leaves' hue touching it and in front of the foliage.
    s.ellipsoids.push_back({c + Eigen::Vector3d(-0.07, 0.01, 0.0), {0.045, 0.02, 0.0015}, kLeaf});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.06, -0.05, -0.02), {0.02, 0.045, 0.0015}, kLeaf});
    Rendered rd = render(s);
    // Stereo-like noise, sigma = 0.0045 z^2: 10 mm at 1.5 m, well above 0.15
    // of the fruit's 34 mm radius.
    add_depth_noise(rd.frame.depth_m, rng, 0.0045);
    const cv::Mat hsv = hsv_of(rd.frame.bgr);
    auto fruit_candidates = [&](const FruitSegmentationConfig& fc) {
      int n = 0;
      for (const auto& b : segment_fruit_candidates(hsv, rd.frame.depth_m, K, fc, std::nullopt, 64))
        n += cv::countNonZero(b.mask & (rd.ids == 0)) > 0.8 * b.area_px &&
             cv::countNonZero(b.mask & (rd.ids == 0)) > 0.5 * cv::countNonZero(rd.ids == 0);
      return n;
    };
    INFO("camera " << K.width << "x" << K.height);
    PipelineConfig cfg;
    CHECK(fruit_candidates(cfg.fruit) == 1);
    // Judged against 0.15 radii alone, its noisy sphere is no fruit.
    cfg.fruit.shape.rms_noise_per_m2 = 0;
    CHECK(fruit_candidates(cfg.fruit) == 0);
  }
}
