// Sec. IV-A/IV-B on any camera and every fruit colour: the same ray-cast
// fruit seen by a 1920x1080 Azure-Kinect-like camera (fx 917, depth holes
// at edges and on the fruit, sensor noise), a 640x480 D435 and a 240x240
// crop is found with its size within 10%; green and yellow apples are told
// from leaves of their hue by their depth shape; a flat fruit-coloured disc
// is no fruit.
#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_shape.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kRedApple{40, 35, 190};
const cv::Vec3b kGreenApple{50, 200, 170};   // yellow-green (OpenCV hue ~36)
const cv::Vec3b kLeafYellowGreen{40, 150, 120};  // a leaf of nearly the same hue
const cv::Vec3b kLeafGreen{50, 140, 90};
const cv::Vec3b kBark{62, 78, 96};

Intrinsics azure_kinect() {
  Intrinsics K;
  K.width = 1920, K.height = 1080, K.fx = K.fy = 917.0, K.cx = 959.5, K.cy = 539.5;
  return K;
}

// A 240x240 crop of a camera around pixel (u, v): same focal length.
Intrinsics crop(const Intrinsics& K, double u, double v) {
  Intrinsics C = K;
  C.width = C.height = 240;
  C.cx = K.cx - (u - 120), C.cy = K.cy - (v - 120);
  return C;
}

// Real-sensor depth: zeros where the depth steps (edges of objects, a few
// pixels wide), a band of zeros at the left image edge, random dropouts on
// shiny skin, and noise growing with z^2 (time-of-flight / stereo-like).
void add_sensor_effects(Rendered& r, std::mt19937& rng) {
  cv::Mat& z = r.frame.depth_m;
  cv::Mat edges = cv::Mat::zeros(z.size(), CV_8UC1);
  for (int v = 1; v + 1 < z.rows; ++v)
    for (int u = 1; u + 1 < z.cols; ++u)
      if (r.ids.at<int>(v, u) != r.ids.at<int>(v, u + 1) || r.ids.at<int>(v, u) != r.ids.at<int>(v + 1, u))
        edges.at<uchar>(v, u) = 255;
  const int k = std::max(3, z.cols / 320) | 1;
  cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  z.setTo(0, edges);
  z.colRange(0, z.cols / 24).setTo(0);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> n01(0, 1);
  for (int v = 0; v < z.rows; ++v)
    for (int u = 0; u < z.cols; ++u) {
      float& d = z.at<float>(v, u);
      if (d <= 0) continue;
      if (r.ids.at<int>(v, u) >= 0 && r.ids.at<int>(v, u) < 1000 && u01(rng) < 0.03) { d = 0; continue; }
      d = static_cast<float>(d + (0.001 + 0.0015 * d * d) * n01(rng));
    }
}

// A red apple with a branch across its lower part, centred at (u, v) px.
RayScene apple_with_branch(const Intrinsics& K, double u, double v, double z, double radius) {
  RayScene s;
  s.K = K;
  s.background_z = 1.9;
  const Eigen::Vector3d c = backproject(K, u, v, z);
  s.ellipsoids.push_back({c, {radius, radius, radius}, kRedApple});
  // 7 cm in front, on the ray through the apple's lower half (off the axis,
  // a branch straight in front in z would project beside the apple).
  const Eigen::Vector3d b = backproject(K, u, v + 0.5 * radius * K.fy / z, z - 0.07);
  s.cylinders.push_back({{b.x() - 0.3, b.y(), b.z()}, {b.x() + 0.3, b.y(), b.z()}, 0.01, kBark});
  return s;
}

double size_error(const PipelineResult& res, double diameter) {
  return res.fruit ? std::abs(res.fruit->size_m.maxCoeff() - diameter) / diameter : 1.0;
}

}  // namespace

TEST_CASE("any camera: Azure 1920x1080 with depth holes, D435, a 240x240 crop: found, sized within 10%", "[fruit][camera]") {
  std::mt19937 rng(5);
  struct Case {
    const char* name;
    Intrinsics K;
    double u, v, z;
  };
  const Intrinsics az = azure_kinect();
  const std::vector<Case> cases = {
      {"azure near", az, 900, 560, 0.55},      {"azure far", az, 1020, 500, 1.4},
      {"d435", d435(), 330, 250, 0.6},          {"d435 far", d435(), 300, 230, 1.2},
      {"azure crop", crop(az, 700, 400), 120, 118, 0.9},
      // Towards the frame's corner, 34 degrees off the axis: the principal
      // point 440 px outside the crop.
      {"azure off-axis crop", crop(az, 400, 800), 120, 122, 0.8},
  };
  for (const auto& c : cases) {
    const double radius = 0.037;
    const RayScene s = apple_with_branch(c.K, c.u, c.v, c.z, radius);
    Rendered r = render(s);
    add_sensor_effects(r, rng);
    PipelineConfig cfg;
    cfg.fruit.keep_depth_holes = true;  // a real sensor's edge holes stay fruit
    const EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    INFO(c.name << ": status " << to_string(res.status) << ", size error " << size_error(res, 2 * radius));
    REQUIRE(res.fruit.has_value());
    CHECK(res.fruit->type == FruitType::Apple);
    CHECK(res.fruit->occluded);
    CHECK(size_error(res, 2 * radius) <= 0.10);
    RayScene whole = s;
    whole.cylinders.clear();
    CHECK(iou(res.fruit->mask_full, render(whole).ids == 0) >= 0.85);
    CHECK(std::abs(res.fruit->center_m.z() - c.z) < 0.03);
  }
}

TEST_CASE("a requested pixel picks that fruit, the nearest within a radius, or none", "[fruit][target]") {
  RayScene s;
  s.K = d435();
  s.background_z = 1.9;
  s.ellipsoids.push_back({backproject(s.K, 200, 240, 0.7), {0.036, 0.036, 0.036}, kRedApple});
  s.ellipsoids.push_back({backproject(s.K, 440, 240, 0.7), {0.036, 0.036, 0.036}, kRedApple});
  const Rendered r = render(s);
  const EllipseCompletion ellipse;
  const double r_px = 0.036 * 615 / 0.7;
  for (int i = 0; i < 2; ++i) {
    const double u = i == 0 ? 200 : 440;
    for (double off : {0.0, r_px + 0.8 * 0.5 * 0.075 * 615 / 0.7}) {
      PipelineConfig cfg;
      cfg.target_px = Eigen::Vector2d(u + off * (i == 0 ? -1 : 1), 240);
      const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
      REQUIRE(res.fruit.has_value());
      CHECK(res.target_source == TargetSource::Request);
      CHECK(std::abs(res.fruit->center_px.x() - u) < 5);
    }
  }
  PipelineConfig cfg;
  cfg.target_px = Eigen::Vector2d(320, 60);  // far from both
  const PipelineResult none = run_pipeline(r.frame, cfg, ellipse);
  CHECK(none.status == Status::NoFruit);
  CHECK(!none.fruit.has_value());
  CHECK(none.target_source == TargetSource::Request);
  CHECK(run_pipeline(r.frame, PipelineConfig{}, ellipse).target_source == TargetSource::Auto);
}

TEST_CASE("green apples are found among leaves of their hue by depth shape; leaves are not fruit", "[fruit][colour]") {
  for (const Intrinsics& K : {d435(), azure_kinect()}) {
    RayScene s;
    s.K = K;
    s.background_z = 2.2;
    s.background = kLeafGreen;
    const Eigen::Vector3d c = backproject(K, 0.52 * K.width, 0.5 * K.height, 0.65);
    s.ellipsoids.push_back({c, {0.036, 0.036, 0.036}, kGreenApple});
    // Flat leaves of the apple's hue: beside it, behind it, one across its edge in front.
    s.ellipsoids.push_back({c + Eigen::Vector3d(-0.09, -0.02, 0.03), {0.045, 0.022, 0.0015}, kLeafYellowGreen});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.10, 0.05, 0.05), {0.022, 0.045, 0.0015}, kLeafYellowGreen});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.02, 0.10, 0.0), {0.045, 0.022, 0.0015}, kLeafYellowGreen});
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.045, -0.02, -0.05), {0.03, 0.015, 0.0015}, kLeafGreen});
    const Rendered r = render(s);
    cv::Mat hsv;
    cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
    PipelineConfig cfg;
    const auto cands = segment_fruit_candidates(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, 64);
    INFO("camera " << K.width << "x" << K.height << ": " << cands.size() << " candidates");
    int apple = 0, leaves = 0;
    for (const auto& b : cands) {
      const double on_apple = cv::countNonZero(b.mask & (r.ids == 0));
      if (on_apple > 0.8 * b.area_px) ++apple;
      else ++leaves;
    }
    CHECK(apple == 1);
    CHECK(leaves == 0);
    const EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    REQUIRE(res.fruit.has_value());
    CHECK(res.fruit->type == FruitType::Apple);
    CHECK(size_error(res, 0.072) <= 0.10);
    // With the ripe colours only (the paper's single window), no fruit.
    cfg.fruit.green_cultivars = false;
    CHECK(segment_fruit_candidates(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, 64).empty());
  }
}

TEST_CASE("a green fruit's type is a guess unless the type is requested; a red apple's is not", "[fruit][colour]") {
  // The green window searched without a requested type is the apple's, and
  // it also holds unripe lemons and oranges (FruitBlob::type_known).
  const Intrinsics K = d435();
  RayScene s;
  s.K = K;
  s.background_z = 2.2;
  s.background = kLeafGreen;
  s.ellipsoids.push_back({backproject(K, 0.3 * K.width, 0.5 * K.height, 0.65), {0.036, 0.036, 0.036}, kGreenApple});
  s.ellipsoids.push_back({backproject(K, 0.7 * K.width, 0.5 * K.height, 0.65), {0.036, 0.036, 0.036}, kRedApple});
  const Rendered r = render(s);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const PipelineConfig cfg;
  auto known = [&](std::optional<FruitType> type, int object) -> std::optional<bool> {
    for (const auto& b : segment_fruit_candidates(hsv, r.frame.depth_m, K, cfg.fruit, type, 64))
      if (cv::countNonZero(b.mask & (r.ids == object)) > 0.8 * b.area_px) return b.type_known;
    return std::nullopt;
  };
  CHECK(known(std::nullopt, 0) == std::optional<bool>(false));
  CHECK(known(std::nullopt, 1) == std::optional<bool>(true));
  CHECK(known(FruitType::Apple, 0) == std::optional<bool>(true));
  CHECK(known(FruitType::Apple, 1) == std::optional<bool>(true));
}

TEST_CASE("a flat fruit-coloured disc and a ball twice a fruit's size are not fruit", "[fruit][decoy]") {
  RayScene s;
  s.K = d435();
  s.background_z = 1.9;
  s.ellipsoids.push_back({backproject(s.K, 200, 240, 0.7), {0.037, 0.037, 0.002}, kRedApple});   // disc
  s.ellipsoids.push_back({backproject(s.K, 450, 240, 0.9), {0.08, 0.08, 0.08}, kRedApple});     // large ball
  s.ellipsoids.push_back({backproject(s.K, 330, 120, 0.7), {0.036, 0.036, 0.036}, kRedApple});  // the apple
  const Rendered r = render(s);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  PipelineConfig cfg;
  cfg.fruit.shape.reject_non_spheres = true;
  const auto cands = segment_fruit_candidates(hsv, r.frame.depth_m, s.K, cfg.fruit, std::nullopt, 64);
  REQUIRE(cands.size() == 1);
  CHECK(cv::countNonZero(cands[0].mask & (r.ids == 2)) > 0.9 * cands[0].area_px);
  // The disc is taken for fruit when shape evidence is off.
  cfg.fruit.shape.reject_non_spheres = false;
  CHECK(segment_fruit_candidates(hsv, r.frame.depth_m, s.K, cfg.fruit, std::nullopt, 64).size() == 2);
}

TEST_CASE("an unripe green-yellow lemon is found when lemons are requested", "[fruit][colour]") {
  RayScene s;
  s.K = d435();
  s.background_z = 1.9;
  s.ellipsoids.push_back({backproject(s.K, 320, 240, 0.6), {0.03, 0.03, 0.03}, kGreenApple});
  const Rendered r = render(s);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Lemon;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(res.fruit.has_value());
  CHECK(res.fruit->type == FruitType::Lemon);
  CHECK(size_error(res, 0.06) <= 0.10);
}
