// The depth sphere's silhouette after the completion (sphere_completion.hpp;
// docs/method.md, "The depth sphere's silhouette"): a visible cap whose depth
// fits a fruit-sized sphere widens the completed mask to what the camera
// sees of that sphere and cuts what lies well beyond it; a flat leaf, a ball
// larger than any fruit and a disabled rule leave the mask as it is.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "pipeline/config.hpp"
#include "pipeline/sphere_completion.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

struct Case {
  Intrinsics K;
  double z;
};

// The two cameras the pipeline is measured on: a D435's colour stream at
// 0.7 m and a 1920x1080 time-of-flight frame at 1.2 m.
std::vector<Case> cameras() { return {{centred_camera(640, 480, 615), 0.7}, {centred_camera(1920, 1080, 917), 1.2}}; }

// An apple of radius r at depth z on the optical axis, with a flat leaf 5 cm
// in front of its lower part; the visible mask is what shows of the apple.
struct Scene {
  Rendered with_leaf, apple_alone;
  cv::Mat visible, truth;
};

Scene apple_behind_leaf(const Case& c, double r, double leaf_drop_radii) {
  RayScene s;
  s.K = c.K;
  s.background_z = c.z + 0.5;
  const Eigen::Vector3d centre_m = backproject(c.K, c.K.cx, c.K.cy, c.z);
  s.ellipsoids.push_back({centre_m, {r, r, r}, cv::Vec3b{40, 30, 185}});
  Scene out;
  out.apple_alone = render(s);
  const Eigen::Vector3d leaf_m = centre_m + Eigen::Vector3d(0, leaf_drop_radii * r, -r - 0.05);
  s.ellipsoids.push_back({leaf_m, {0.07, 0.04, 0.004}, cv::Vec3b{40, 130, 60}});
  out.with_leaf = render(s);
  out.visible = out.with_leaf.ids == 0;
  out.truth = out.apple_alone.ids == 0;
  return out;
}

cv::Rect roi_around(const cv::Mat& truth, int pad) {
  const cv::Rect b = cv::boundingRect(truth);
  return {b.x - pad, b.y - pad, b.width + 2 * pad, b.height + 2 * pad};
}

cv::Mat image_of(const cv::Mat& roi_mask, const cv::Rect& roi, const cv::Size& size) {
  cv::Mat out = cv::Mat::zeros(size, CV_8UC1);
  const cv::Rect in = roi & cv::Rect(0, 0, size.width, size.height);
  roi_mask(in - roi.tl()).copyTo(out(in));
  return out;
}

// A visible apple as the segmentation hands it over.
FruitBlob apple_blob(const cv::Mat& visible) {
  FruitBlob b;
  b.type = FruitType::Apple;
  b.mask = visible;
  b.bbox = cv::boundingRect(visible);
  return b;
}

const FruitProfile& apple_profile() {
  static const FruitSegmentationConfig cfg;
  return cfg.apple;
}

}  // namespace

TEST_CASE("the silhouette of a sphere on the optical axis is the disc of its tangent cone", "[completion][sphere]") {
  for (const Case& c : cameras()) {
    SphereFit fit;
    fit.center_m = Eigen::Vector3d(0, 0, c.z);
    fit.radius_m = 0.04;
    const cv::Rect roi(0, 0, c.K.width, c.K.height);
    const cv::Mat s = sphere_silhouette(fit, c.K, roi);
    // The cone's half-angle a: sin a = r / z; the disc's radius is f tan a.
    const double r_px = c.K.fx * std::tan(std::asin(fit.radius_m / c.z));
    CHECK(cv::countNonZero(s) == Approx(CV_PI * r_px * r_px).epsilon(0.02));
    const cv::Mat wider = sphere_silhouette(fit, c.K, roi, 1.2);
    CHECK(cv::countNonZero(wider & ~s) > 0);
    CHECK(cv::countNonZero(s & ~wider) == 0);  // nested
  }
}

TEST_CASE("a visible cap that fits an apple-sized sphere widens an under-completed mask to its silhouette",
          "[completion][sphere]") {
  for (const Case& c : cameras()) {
    const double r = 0.037;
    Scene sc = apple_behind_leaf(c, r, 0.6);
    std::mt19937 rng(7);
    add_depth_noise(sc.with_leaf.frame.depth_m, rng, 0.001);
    const cv::Rect roi = roi_around(sc.truth, 20);
    // An estimator that completed nothing: the visible part as the full mask.
    cv::Mat full_roi = cv::Mat::zeros(roi.size(), CV_8UC1);
    sc.visible(roi & cv::Rect(0, 0, c.K.width, c.K.height)).copyTo(full_roi(
        (roi & cv::Rect(0, 0, c.K.width, c.K.height)) - roi.tl()));
    const double before = iou(image_of(full_roi, roi, sc.truth.size()), sc.truth);
    widen_to_sphere(full_roi, roi, apple_blob(sc.visible), sc.with_leaf.frame.depth_m, c.K, apple_profile(),
                    SphereCompletionConfig{});
    const double after = iou(image_of(full_roi, roi, sc.truth.size()), sc.truth);
    INFO("camera " << c.K.width << "x" << c.K.height << ": IoU " << before << " -> " << after);
    CHECK(before < 0.7);
    CHECK(after > 0.9);
  }
}

TEST_CASE("an over-grown completion is cut to the sphere's neighbourhood", "[completion][sphere]") {
  for (const Case& c : cameras()) {
    const double r = 0.037;
    Scene sc = apple_behind_leaf(c, r, 0.6);
    const cv::Rect roi = roi_around(sc.truth, 60);
    // A completion twice the apple's size (a neighbour taken in).
    SphereFit twice;
    twice.center_m = backproject(c.K, c.K.cx, c.K.cy, c.z);
    twice.radius_m = 2 * r;
    cv::Mat full_roi = sphere_silhouette(twice, c.K, roi);
    const double before = iou(image_of(full_roi, roi, sc.truth.size()), sc.truth);
    const SphereCompletionConfig cfg;
    widen_to_sphere(full_roi, roi, apple_blob(sc.visible), sc.with_leaf.frame.depth_m, c.K, apple_profile(), cfg);
    SphereFit limit;
    limit.center_m = twice.center_m;
    limit.radius_m = 1.3 * r;  // the cut's 1.2 of a fit that may run a little large
    const cv::Mat beyond = full_roi & ~sphere_silhouette(limit, c.K, roi);
    CHECK(cv::countNonZero(beyond) == 0);
    // What stays is the 1.2 x silhouette: (1 / 1.2)^2 of it is the apple.
    const double after = iou(image_of(full_roi, roi, sc.truth.size()), sc.truth);
    INFO("IoU " << before << " -> " << after);
    CHECK(before < 0.3);
    CHECK(after > 0.65);
  }
}

TEST_CASE("a flat leaf, a ball larger than any fruit and the rule switched off leave the mask as it is",
          "[completion][sphere]") {
  const Case c = cameras().front();
  auto unchanged = [&](const RayScene& s, const SphereCompletionConfig& cfg) {
    const Rendered rd = render(s);
    const cv::Mat visible = rd.ids == 0;
    const cv::Rect roi = roi_around(visible, 20);
    cv::Mat full_roi = cv::Mat::zeros(roi.size(), CV_8UC1);
    cv::rectangle(full_roi, cv::Rect(20, 20, 10, 10), cv::Scalar(255), cv::FILLED);
    const cv::Mat before = full_roi.clone();
    widen_to_sphere(full_roi, roi, apple_blob(visible), rd.frame.depth_m, c.K, apple_profile(), cfg);
    return cv::countNonZero(full_roi != before) == 0;
  };
  const Eigen::Vector3d centre_m(0, 0, c.z);
  RayScene leaf;
  leaf.K = c.K;
  leaf.background_z = c.z + 0.5;
  leaf.ellipsoids.push_back({centre_m, {0.04, 0.04, 0.003}, cv::Vec3b{40, 130, 60}});
  CHECK(unchanged(leaf, SphereCompletionConfig{}));
  RayScene ball = leaf;
  ball.ellipsoids[0] = {Eigen::Vector3d(0, 0, 1.0), {0.1, 0.1, 0.1}, cv::Vec3b{40, 30, 185}};
  CHECK(unchanged(ball, SphereCompletionConfig{}));
  RayScene apple = leaf;
  apple.ellipsoids[0] = {centre_m, {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}};
  SphereCompletionConfig off;
  off.max_rms_vs_plane = 0;  // no fit is trusted
  off.trim_max_rms_vs_plane = 0;
  CHECK(unchanged(apple, off));
  CHECK_FALSE(unchanged(apple, SphereCompletionConfig{}));  // the same apple with the rule
}

TEST_CASE("the sphere is trusted only with a fruit's radius and a clear lead over the plane", "[completion][sphere]") {
  const FruitProfile& p = apple_profile();
  SphereFit fit;
  fit.valid = true;
  fit.points = 500;
  fit.radius_m = 0.035;
  fit.rms_m = 0.001;
  fit.plane_rms_m = 0.006;
  const SphereCompletionConfig cfg;
  CHECK(sphere_fit_trusted(fit, p, cfg, cfg.max_rms_vs_plane));
  SphereFit flat = fit;
  flat.rms_m = 0.3 * fit.plane_rms_m;
  CHECK_FALSE(sphere_fit_trusted(flat, p, cfg, cfg.max_rms_vs_plane));
  CHECK(sphere_fit_trusted(flat, p, cfg, cfg.trim_max_rms_vs_plane));  // enough for the cut
  SphereFit flatter = fit;
  flatter.rms_m = 0.6 * fit.plane_rms_m;
  CHECK_FALSE(sphere_fit_trusted(flatter, p, cfg, cfg.trim_max_rms_vs_plane));
  SphereFit small = fit;
  small.radius_m = 0.7 * 0.5 * p.min_diameter_m;
  CHECK_FALSE(sphere_fit_trusted(small, p, cfg, cfg.max_rms_vs_plane));
  SphereFit large = fit;
  large.radius_m = 1.05 * 0.5 * p.max_diameter_m;
  CHECK_FALSE(sphere_fit_trusted(large, p, cfg, cfg.max_rms_vs_plane));
  SphereFit few = fit;
  few.points = cfg.min_points - 1;
  CHECK_FALSE(sphere_fit_trusted(few, p, cfg, cfg.max_rms_vs_plane));
}
