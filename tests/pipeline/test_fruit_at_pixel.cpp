// Target choice with a requested pixel, the depth fallback
// (fruit_at_pixel.hpp): a fruit-sized sphere in the depth at the pixel is
// the fruit when no colour search finds one there; a flat leaf and a ball
// twice a fruit's size are not.
#include <cmath>
#include <random>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_at_pixel.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kGreenApple{50, 200, 170};      // yellow-green (OpenCV hue ~36)
const cv::Vec3b kLeafYellowGreen{40, 150, 120};  // a leaf of nearly the same hue

// A green apple of radius 36 mm at pixel (u, v), depth z, behind two leaves
// of its hue that cross it (its visible part is far from convex), with
// leaves beside it and stereo-like depth noise.
Rendered apple_behind_leaves(const Intrinsics& K, double u, double v, double z,
                             const std::vector<Ellipsoid>& more = {}) {
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  const Eigen::Vector3d c = backproject(K, u, v, z);
  s.ellipsoids.push_back({c, {0.036, 0.036, 0.036}, kGreenApple});
  s.ellipsoids.push_back({c + Eigen::Vector3d(-0.02, -0.012, -0.05), {0.05, 0.012, 0.0015}, kLeafYellowGreen});
  s.ellipsoids.push_back({c + Eigen::Vector3d(0.015, 0.02, -0.06), {0.012, 0.05, 0.0015}, kLeafYellowGreen});
  s.ellipsoids.push_back({c + Eigen::Vector3d(-0.10, 0.03, 0.02), {0.045, 0.022, 0.0015}, kLeafYellowGreen});
  s.ellipsoids.push_back({c + Eigen::Vector3d(0.10, -0.04, 0.04), {0.022, 0.045, 0.0015}, kLeafYellowGreen});
  s.ellipsoids.insert(s.ellipsoids.end(), more.begin(), more.end());
  Rendered r = render(s);
  std::mt19937 rng(7);
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  return r;
}

double share_on(const cv::Mat& mask, const cv::Mat& truth) {
  const double n = cv::countNonZero(mask);
  return n > 0 ? cv::countNonZero(mask & truth) / n : 0.0;
}

}  // namespace

TEST_CASE("a fruit-sized sphere at the named pixel is the fruit, on a D435 and a 240x240 crop of a 1920x1080 camera",
          "[fruit][target]") {
  const Intrinsics cams[] = {centred_camera(640, 480, 615.0), centred_camera(240, 240, 917.0)};
  for (const Intrinsics& K : cams) {
    const double u = 0.5 * K.width + 4, v = 0.5 * K.height - 3;
    const Rendered r = apple_behind_leaves(K, u, v, 0.7);
    cv::Mat hsv;
    cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
    const cv::Mat apple = r.ids == 0;
    INFO("camera " << K.width << "x" << K.height);
    PipelineConfig cfg;
    const std::optional<FruitBlob> b = fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v});
    REQUIRE(b.has_value());
    CHECK(share_on(b->mask, apple) >= 0.95);
    CHECK(iou(b->mask, apple) >= 0.75);
    // The visible part's median depth: the front half of a 36 mm sphere.
    CHECK(b->depth_median_m > 0.7 - 0.036);
    CHECK(b->depth_median_m < 0.7 - 0.01);
    // Off the fruit by more than its radius: nothing there.
    const double far_u = u + 3.0 * 0.036 * K.fx / 0.7;
    CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {far_u, v}).has_value());
    cfg.fruit.request_sphere.enabled = false;
    CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v}).has_value());
  }
}

TEST_CASE("a flat leaf and a ball twice a fruit's size at the named pixel are no fruit", "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  s.ellipsoids.push_back({backproject(K, 200, 240, 0.7), {0.045, 0.04, 0.0015}, kLeafYellowGreen});  // leaf
  s.ellipsoids.push_back({backproject(K, 450, 240, 0.9), {0.08, 0.08, 0.08}, kGreenApple});         // ball
  Rendered r = render(s);
  std::mt19937 rng(3);
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const PipelineConfig cfg;
  CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {200, 240}).has_value());
  CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {450, 240}).has_value());
}

TEST_CASE("in a cluster, the sphere centred at the named pixel is the fruit, not the neighbour with more readings",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  const double u = 330, v = 236;
  // The named apple behind a leaf over its centre; a neighbour in front of
  // it, fully in view, whose disc (33 px at 0.68 m) also holds the pixel,
  // 31 px from its centre; 77 mm between the centres (no overlap).
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  s.ellipsoids.push_back({backproject(K, u, v, 0.75), {0.036, 0.036, 0.036}, kGreenApple});
  s.ellipsoids.push_back({backproject(K, u + 31, v, 0.68), {0.036, 0.036, 0.036}, kGreenApple});
  s.ellipsoids.push_back({backproject(K, u - 2, v, 0.66), {0.008, 0.05, 0.0015}, kLeafYellowGreen});
  Rendered r = render(s);
  std::mt19937 rng(11);
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const cv::Mat named = r.ids == 0, neighbour = r.ids == 1;
  REQUIRE(r.ids.at<int>(cv::Point(330, 236)) == 2);  // the pixel shows the leaf
  REQUIRE(cv::countNonZero(neighbour) > cv::countNonZero(named));
  PipelineConfig cfg;
  const std::optional<FruitBlob> b = fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v});
  REQUIRE(b.has_value());
  CHECK(share_on(b->mask, named) >= 0.9);
  // The first sphere accepted, most readings first: the neighbour.
  cfg.fruit.request_sphere.nearest_centre = false;
  const std::optional<FruitBlob> first = fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v});
  REQUIRE(first.has_value());
  CHECK(share_on(first->mask, neighbour) >= 0.9);
}

TEST_CASE("a small fruit more than half behind leaves is found at the named pixel on the finer grid, not the former one",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  const double u = 300, v = 250, z = 1.0;
  // A 50 mm green fruit (a radius of 15 px at 1 m) behind two leaves of its
  // hue that hide 56 % of it.
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  const Eigen::Vector3d c = backproject(K, u, v, z);
  s.ellipsoids.push_back({c, {0.025, 0.025, 0.025}, kGreenApple});
  s.ellipsoids.push_back({c + Eigen::Vector3d(-0.012, 0.012, -0.05), {0.028, 0.022, 0.0015}, kLeafYellowGreen});
  s.ellipsoids.push_back({c + Eigen::Vector3d(0.03, 0.02, -0.06), {0.012, 0.02, 0.0015}, kLeafYellowGreen});
  Rendered r = render(s);
  std::mt19937 rng(5);
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const cv::Mat fruit = r.ids == 0;
  const double disc = CV_PI * std::pow(0.025 * K.fx / z, 2);
  INFO("visible share of the disc " << cv::countNonZero(fruit) / disc);
  REQUIRE(cv::countNonZero(fruit) < 0.5 * disc);
  PipelineConfig cfg;
  const std::optional<FruitBlob> b = fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v});
  REQUIRE(b.has_value());
  CHECK(share_on(b->mask, fruit) >= 0.9);
  // 2000 readings over the window (about 200 px across) leave too few on it.
  cfg.fruit.request_sphere.max_points = 2000;
  CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {u, v}).has_value());
}

TEST_CASE("the pipeline falls back on the depth sphere at a named pixel, or at the centre, that the colour search misses",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  const Rendered r = apple_behind_leaves(K, 330, 236, 0.7);
  PipelineConfig cfg;
  cfg.fruit.green_cultivars = false;  // the ripe colours only: no colour search sees a green apple
  const EllipseCompletion ellipse(cfg.ellipse);
  // No pixel named: the sphere at the image centre (the camera is aimed at the fruit).
  const PipelineResult aimed = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(aimed.fruit.has_value());
  CHECK(share_on(aimed.fruit->mask_visible, r.ids == 0) >= 0.95);
  cfg.target.centre_sphere = false;
  CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  cfg.target_px = Eigen::Vector2d(330, 236);
  const PipelineResult named = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(named.fruit.has_value());
  CHECK(share_on(named.fruit->mask_visible, r.ids == 0) >= 0.95);
  const double d = named.fruit->size_m.maxCoeff();
  CHECK(std::abs(d - 0.072) / 0.072 <= 0.10);
  cfg.fruit.request_sphere.enabled = false;
  CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
}

TEST_CASE("a named pixel on a fruit only the depth finds gives that fruit, not the colour-found neighbour beside it",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  // A red apple in front of the green one, its visible part 17 px from the
  // named pixel (within one expected radius, 33 px at its depth).
  const Ellipsoid red{backproject(K, 380, 236, 0.66), {0.036, 0.036, 0.036}, cv::Vec3b(40, 35, 190)};
  const Rendered r = apple_behind_leaves(K, 330, 236, 0.7, {red});
  const cv::Mat green_apple = r.ids == 0, red_apple = r.ids == 5;
  PipelineConfig cfg;
  cfg.fruit.green_cultivars = false;  // the ripe colours only: no colour search sees the green apple
  cfg.target_px = Eigen::Vector2d(330, 236);
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult named = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(named.fruit.has_value());
  CHECK(share_on(named.fruit->mask_visible, green_apple) >= 0.95);
  // The former order: the colour-found neighbour within one radius first.
  for (int restore = 0; restore < 2; ++restore) {
    PipelineConfig old = cfg;
    (restore == 0 ? old.fruit.request_sphere_first : old.fruit.request_contained_first) = false;
    const PipelineResult beside = run_pipeline(r.frame, old, ellipse);
    REQUIRE(beside.fruit.has_value());
    CHECK(share_on(beside.fruit->mask_visible, red_apple) >= 0.9);
  }
}

TEST_CASE("the depth sphere search copes with no depth, a corner pixel, a tiny image and a huge window", "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  Rendered r = apple_behind_leaves(K, 320, 240, 0.7);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  PipelineConfig cfg;
  const cv::Mat no_depth = cv::Mat::zeros(r.frame.depth_m.size(), CV_32FC1);
  CHECK_FALSE(fruit_sphere_at(hsv, no_depth, K, cfg.fruit, std::nullopt, {320, 240}).has_value());
  CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {0, 0}).has_value());
  CHECK_FALSE(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {-5, 900}).has_value());
  const cv::Rect tiny(312, 232, 16, 16);
  Intrinsics Kt = K;
  Kt.width = Kt.height = 16, Kt.cx -= tiny.x, Kt.cy -= tiny.y;
  CHECK_NOTHROW(fruit_sphere_at(hsv(tiny).clone(), r.frame.depth_m(tiny).clone(), Kt, cfg.fruit, std::nullopt, {8, 8}));
  // A window beyond any int: clamped to the image, not undefined.
  cfg.fruit.request_sphere.window_radii = 1e12;
  CHECK_NOTHROW(fruit_sphere_at(hsv, r.frame.depth_m, K, cfg.fruit, std::nullopt, {320, 240}));
}
