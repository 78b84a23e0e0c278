// Sec. IV-A, thin appendages of the visible fruit (fruit_appendages.hpp;
// docs/method.md, "Thin appendages of the visible fruit"): a bark-coloured
// branch lying across an orange and out beyond it leaves the fruit's visible
// part outside the fruit's silhouette; a rim of the fruit cut thin by a leaf
// stays.
#include <catch2/catch.hpp>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_appendages.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kOrange{20, 120, 230};
const cv::Vec3b kLightBark{30, 110, 200};  // orange-brown bark: inside the orange window (hue ~15)
const cv::Vec3b kLeaf{40, 90, 40};

}  // namespace

TEST_CASE("a bark-coloured branch across a fruit is cut off its visible part, and its box is the fruit's",
          "[fruit][size]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  const Eigen::Vector3d c = backproject(K, 320, 240, 0.8);
  s.ellipsoids.push_back({c, {0.038, 0.038, 0.038}, kOrange});
  // Across the fruit's front, in front of its surface, out beyond its left side.
  s.cylinders.push_back({c + Eigen::Vector3d(-0.16, 0.02, -0.036), c + Eigen::Vector3d(0.025, 0.02, -0.036), 0.009,
                         kLightBark});
  const Rendered r = render(s);
  const cv::Mat fruit = r.ids == 0, branch = r.ids == 1000;
  // The visible part as colour and depth give it when the bark passes the
  // fruit's window: the fruit and the branch's pixels.
  FruitBlob b;
  b.type = FruitType::Orange;
  b.mask = fruit | branch;
  b.bbox = cv::boundingRect(b.mask);
  b.area_px = cv::countNonZero(b.mask);
  b.depth_median_m = 0.78;
  const FruitBlob pruned = prune_appendages(b, K, FruitSegmentationConfig{}, AppendageConfig{});
  // The branch outside the fruit's silhouette goes, but for a stub of the
  // reach kept around the body (AppendageConfig::corner_reach_radii); over
  // the fruit it stays, where neither colour nor depth tells it apart.
  cv::Mat silhouette = cv::Mat::zeros(fruit.size(), CV_8UC1);
  cv::circle(silhouette, cv::Point(320, 240), static_cast<int>(std::ceil(0.038 * 615.0 / 0.8)) + 1, 255, cv::FILLED);
  const cv::Mat tail = branch & ~silhouette;
  REQUIRE(cv::countNonZero(tail) > 500);
  CHECK(cv::countNonZero(pruned.mask & tail) < 0.1 * cv::countNonZero(tail));
  CHECK(cv::countNonZero(pruned.mask & fruit) >= 0.95 * cv::countNonZero(fruit));
  const cv::Rect truth = cv::boundingRect(fruit);
  CHECK(std::abs(pruned.bbox.width - truth.width) <= 8);
  CHECK(std::abs(pruned.bbox.height - truth.height) <= 2);
  CHECK(pruned.area_px == cv::countNonZero(pruned.mask));
  CHECK(b.bbox.width > truth.width + 40);  // the branch did widen the box
}

TEST_CASE("a rim of the fruit cut thin by a leaf stays in its visible part; a body all thin is kept whole",
          "[fruit][size]") {
  const Intrinsics K = centred_camera(640, 480, 615.0);
  const Eigen::Vector3d c = backproject(K, 320, 240, 0.8);
  const double diameter_px = 0.075 * 615.0 / 0.78;
  FruitSegmentationConfig fc;
  AppendageConfig ac;
  auto visible_blob = [&](const Ellipsoid& leaf) {
    RayScene s;
    s.K = K;
    s.background_z = 2.0;
    s.ellipsoids.push_back({c, {0.038, 0.038, 0.038}, kOrange});
    s.ellipsoids.push_back(leaf);
    const Rendered r = render(s);
    FruitBlob b;
    b.type = FruitType::Orange;
    b.mask = r.ids == 0;
    b.bbox = cv::boundingRect(b.mask);
    b.area_px = cv::countNonZero(b.mask);
    b.depth_median_m = 0.78;
    return b;
  };
  // A narrow leaf right of the middle leaves a body on the left and a rim
  // 6 px thin on the right: all within the fruit's disc, so all of it stays.
  const FruitBlob rim = visible_blob({c + Eigen::Vector3d(0.022, 0, -0.045), {0.008, 0.03, 0.0015}, kLeaf});
  REQUIRE(rim.area_px > 0.2 * diameter_px * diameter_px);
  const FruitBlob kept = prune_appendages(rim, K, fc, ac);
  CHECK(cv::countNonZero(kept.mask) >= 0.97 * rim.area_px);
  AppendageConfig cut_all = ac;
  cut_all.max_outside_share = -1;  // every thin piece goes
  CHECK(cv::countNonZero(prune_appendages(rim, K, fc, cut_all).mask) < 0.97 * rim.area_px);
  // A leaf over the middle leaves a crescent thinner than the disc: the
  // opening would keep too little of it, so the mask stays as it was.
  const FruitBlob crescent = visible_blob({c + Eigen::Vector3d(0.01, -0.008, -0.045), {0.032, 0.032, 0.0015}, kLeaf});
  REQUIRE(crescent.area_px > 0);
  CHECK(cv::countNonZero(prune_appendages(crescent, K, fc, cut_all).mask) == crescent.area_px);
  // Off: as given.
  AppendageConfig off = ac;
  off.disc_diameters = 0;
  CHECK(cv::countNonZero(prune_appendages(rim, K, fc, off).mask) == rim.area_px);
}
