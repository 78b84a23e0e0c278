// Sec. IV-A on hard frames: far clusters under stereo depth noise (the
// depth-edge step floored by noise_per_m2 z^2, fruit_split.hpp), green
// apples whose hue is the leaves' found as spheres in the depth
// (FruitShapeConfig::sphere_seeds, fruit_shape.hpp), and a requested target
// searched again in a window around the pixel (segment_fruit_near).
#include <cmath>
#include <random>
#include <set>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_shape.hpp"
#include "pipeline/fruit_split.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kRedApple{40, 35, 190};
const cv::Vec3b kLeafHueGreen{60, 170, 110};  // OpenCV hue ~46: a leaf's and a green apple's

// Stereo-like depth noise, sigma = 0.0026 z^2 (a D435 at 848 px), and holes
// (zeros) in a band at the left edge.
void add_stereo_noise(cv::Mat& z, std::mt19937& rng) {
  add_depth_noise(z, rng, 0.0026);
  z.colRange(0, z.cols / 20).setTo(0);
}

// The id of the scene object most of `mask` lies on (-1: background).
int majority_id(const cv::Mat& mask, const cv::Mat& ids) {
  int best = -1, best_n = 0;
  for (int id = 0; id < 8; ++id) {
    const int n = cv::countNonZero(mask & (ids == id));
    if (n > best_n) best = id, best_n = n;
  }
  return best;
}

}  // namespace

TEST_CASE("far touching apples under stereo depth noise split into one part per fruit", "[fruit][cluster][far]") {
  std::mt19937 rng(11);
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(1920, 1080, 917)}) {
    RayScene s;
    s.K = K;
    s.background_z = 2.6;
    const double z = 1.4, r = 0.036;
    const Eigen::Vector3d c = backproject(K, 0.5 * K.width, 0.5 * K.height, z);
    s.ellipsoids.push_back({c, {r, r, r}, kRedApple});
    s.ellipsoids.push_back({c + Eigen::Vector3d(1.7 * r, 0.3 * r, 0.004), {r, r, r}, kRedApple});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.6 * r, 1.7 * r, -0.004), {r, r, r}, kRedApple});
    Rendered rd = render(s);
    add_stereo_noise(rd.frame.depth_m, rng);
    const cv::Mat cluster = ((rd.ids >= 0) & (rd.ids < 3)) & (rd.frame.depth_m > 0);
    FruitSplitConfig cfg;
    const double d_px = 0.075 * K.fx / z;
    const std::vector<cv::Mat> parts = split_touching_fruit(cluster, rd.frame.depth_m, d_px, 0.0375, cfg);
    INFO("camera " << K.width << "x" << K.height << ": " << parts.size() << " parts");
    REQUIRE(parts.size() == 3);
    std::set<int> ids;
    for (const cv::Mat& p : parts) ids.insert(majority_id(p, rd.ids));
    CHECK(ids == std::set<int>{0, 1, 2});
    // Without the noise floor the fixed step (0.3 R, 11 mm) cuts the fruits'
    // own surfaces apart and no fruit-sized core is left to split on.
    cfg.depth_noise_per_m2 = 0;
    CHECK(split_touching_fruit(cluster, rd.frame.depth_m, d_px, 0.0375, cfg).size() < 3);
  }
}

TEST_CASE("a green apple of the leaves' hue is found as a sphere in the depth, the leaves are not", "[fruit][colour][green]") {
  std::mt19937 rng(3);
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(1920, 1080, 917)}) {
    RayScene s;
    s.K = K;
    s.background_z = 2.4;
    const Eigen::Vector3d c = backproject(K, 0.55 * K.width, 0.45 * K.height, 1.0);
    s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, kLeafHueGreen});
    // Flat leaves of exactly its colour: beside it, touching it, behind it.
    s.ellipsoids.push_back({c + Eigen::Vector3d(-0.075, 0.0, 0.01), {0.045, 0.02, 0.0015}, kLeafHueGreen});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.09, 0.04, 0.03), {0.02, 0.045, 0.0015}, kLeafHueGreen});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.0, 0.10, 0.06), {0.05, 0.025, 0.0015}, kLeafHueGreen});
    Rendered rd = render(s);
    add_stereo_noise(rd.frame.depth_m, rng);
    cv::Mat hsv;
    cv::cvtColor(rd.frame.bgr, hsv, cv::COLOR_BGR2HSV);
    PipelineConfig cfg;
    const auto cands = segment_fruit_candidates(hsv, rd.frame.depth_m, K, cfg.fruit, std::nullopt, 64);
    INFO("camera " << K.width << "x" << K.height << ": " << cands.size() << " candidates");
    int apple = 0, other = 0;
    for (const auto& b : cands) (cv::countNonZero(b.mask & (rd.ids == 0)) > 0.8 * b.area_px ? apple : other)++;
    CHECK(apple == 1);
    CHECK(other == 0);
    const EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult res = run_pipeline(rd.frame, cfg, ellipse);
    REQUIRE(res.fruit.has_value());
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.10);
    // As hue blobs (the leaves' histogram peak, one blob with the leaves
    // touching it) the apple is not found on its own.
    cfg.fruit.shape.sphere_seeds = false;
    int alone = 0;
    for (const auto& b : segment_fruit_candidates(hsv, rd.frame.depth_m, K, cfg.fruit, std::nullopt, 64))
      alone += cv::countNonZero(b.mask & (rd.ids == 0)) > 0.8 * b.area_px &&
               cv::countNonZero(b.mask & (rd.ids == 0)) > 0.5 * cv::countNonZero(rd.ids == 0);
    CHECK(alone == 0);
  }
}

TEST_CASE("a fruit-sized flat green disc facing the camera gives no sphere seed", "[fruit][colour][green]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  s.ellipsoids.push_back({backproject(K, 320, 240, 0.8), {0.037, 0.037, 0.0015}, kLeafHueGreen});
  s.ellipsoids.push_back({backproject(K, 480, 240, 0.8), {0.037, 0.037, 0.037}, kLeafHueGreen});
  const Rendered rd = render(s);
  const FruitShapeConfig cfg;
  const cv::Mat mask = (rd.ids >= 0) & (rd.ids < 2);
  const auto seeds = depth_sphere_seeds(mask, rd.frame.depth_m, K.fx, 0.075, cfg);
  int on_disc = 0, on_ball = 0;
  for (const auto& sd : seeds) (rd.ids.at<int>(sd.px) == 0 ? on_disc : on_ball) += rd.ids.at<int>(sd.px) <= 1;
  CHECK(on_disc == 0);
  CHECK(on_ball == 1);
}

TEST_CASE("a requested pixel missed frame-wide is found in a window around it; the window's masks are full-image",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  const Eigen::Vector3d c = backproject(K, 420, 300, 0.9);
  s.ellipsoids.push_back({c, {0.036, 0.036, 0.036}, kLeafHueGreen});
  const Rendered rd = render(s);
  cv::Mat hsv;
  cv::cvtColor(rd.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  FruitSegmentationConfig cfg;
  const auto near = segment_fruit_near(hsv, rd.frame.depth_m, K, cfg, std::nullopt, cv::Point2d(420, 300), 8);
  REQUIRE(near.size() == 1);
  CHECK(near[0].mask.size() == hsv.size());
  const cv::Mat apple = rd.ids == 0;
  CHECK(cv::countNonZero(near[0].mask & apple) > 0.9 * near[0].area_px);
  CHECK(cv::countNonZero(near[0].mask & apple) > 0.8 * cv::countNonZero(apple));
  CHECK((near[0].bbox & cv::boundingRect(apple)).area() > 0.8 * near[0].bbox.area());
  PipelineConfig pc;
  pc.target_px = Eigen::Vector2d(420, 300);
  const EllipseCompletion ellipse(pc.ellipse);
  const PipelineResult res = run_pipeline(rd.frame, pc, ellipse);
  REQUIRE(res.fruit.has_value());
  CHECK(std::abs(res.fruit->center_px.x() - 420) < 4);
  CHECK(std::abs(res.fruit->center_px.y() - 300) < 4);
  pc.target_px = Eigen::Vector2d(100, 80);  // nothing there
  CHECK(run_pipeline(rd.frame, pc, ellipse).status == Status::NoFruit);
}

TEST_CASE("a small red blob in a corner of a green apple's box does not take the apple's place", "[fruit][green]") {
  // A red blob (a fifth of an apple's disc: too small to be a fruit at its
  // depth) in front of a green apple's upper-left edge. Their boxes at the
  // search resolution overlap by more than half of the small one's, their
  // pixels not at all. Judged by the boxes, the green apple was that red
  // blob and was dropped (fruit.green_covered_by_pixels = false), though the
  // blob itself was then too small to be kept.
  const Intrinsics K = centred_camera(640, 480, 615);
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{25, 30, 30};
  s.background_z = 1.5;
  const Eigen::Vector3d c = backproject(K, 320, 240, 0.6);
  s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, kLeafHueGreen});
  s.ellipsoids.push_back({c + Eigen::Vector3d(-0.022, -0.022, -0.03), {0.017, 0.017, 0.017}, kRedApple});
  const Rendered r = render(s);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  auto best_iou = [&](const FruitSegmentationConfig& fc) {
    double best = 0;
    for (const FruitBlob& b : segment_fruit_candidates(hsv, r.frame.depth_m, K, fc, FruitType::Apple, 8))
      best = std::max(best, iou(b.mask, r.ids == 0));
    return best;
  };
  FruitSegmentationConfig fc;
  CHECK(best_iou(fc) >= 0.9);
  fc.green_covered_by_pixels = false;
  CHECK(best_iou(fc) < 0.3);
}
