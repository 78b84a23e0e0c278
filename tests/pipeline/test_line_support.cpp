// The depth check of 3D lines (line_support.hpp, docs/method.md "Lines that
// stand out") and the fruit kept out of the branch mask
// (fruit_pixels_for_branches, "Fruit kept out of the branch mask"): a
// branch in front of a wall is kept, a line lying on the wall, a trunk or
// a leaf is dropped, a hidden line is not judged, on any camera; a twig
// beside a nearer branch is kept only when its other side reads behind it; a
// line between dropouts on a dark surface is dropped; a thin
// fruit-coloured blob along a branch is left to the branch mask, a round
// one and the target are not.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_segmentation.hpp"
#include "pipeline/line_support.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// A horizontal branch (1 cm radius) at 1.0 m, its axis as the line, in
// front of a wall at z_wall (0: no reading, the sky).
struct BranchFrame {
  Rendered r;
  Segment3D axis;
};

BranchFrame branch_before_wall(const Intrinsics& K, double z_wall) {
  RayScene s;
  s.K = K;
  s.background_z = z_wall;
  const Eigen::Vector3d a(-0.15, 0.0, 1.0), b(0.15, 0.0, 1.0);
  s.cylinders.push_back({a, b, 0.01, {60, 80, 100}});
  return {render(s), Segment3D{a, b, false}};
}

}  // namespace

TEST_CASE("a branch in front of a wall or the sky stands out, on any camera", "[line_support]") {
  const LineSupportConfig cfg;
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(1920, 1080, 917),
                              centred_camera(240, 240, 917)}) {
    for (const double z_wall : {1.5, 0.0}) {
      const BranchFrame bf = branch_before_wall(K, z_wall);
      const double share = line_stand_out_share(bf.axis, bf.r.frame.depth_m, K, cfg);
      CAPTURE(K.width, z_wall, share);
      CHECK(share > 0.9);
      CHECK(keep_lines_standing_out({bf.axis}, bf.r.frame.depth_m, K, cfg).size() == 1);
    }
  }
}

TEST_CASE("a line lying on a wall, a trunk or a fruit does not stand out", "[line_support]") {
  const LineSupportConfig cfg;
  const Intrinsics K = centred_camera(640, 480, 615);
  SECTION("a flat wall at the line's depth (bark texture behind the tree)") {
    const cv::Mat wall(K.height, K.width, CV_32FC1, cv::Scalar(1.0f));
    const Segment3D on_wall{{-0.1, 0.05, 1.0}, {0.1, -0.05, 1.0}, false};
    CHECK(line_stand_out_share(on_wall, wall, K, cfg) == Approx(0.0));
    CHECK(keep_lines_standing_out({on_wall}, wall, K, cfg).empty());
  }
  SECTION("along a trunk 20 cm wide, against the sky") {
    RayScene s;
    s.K = K;
    s.cylinders.push_back({{0.0, -0.3, 1.2}, {0.0, 0.3, 1.2}, 0.10, {50, 60, 70}});
    const Rendered r = render(s);
    const Segment3D along{{0.0, -0.2, 1.1}, {0.0, 0.2, 1.1}, false};  // on the trunk's front
    CHECK(line_stand_out_share(along, r.frame.depth_m, K, cfg) < cfg.min_share);
  }
  SECTION("along a leaf 10 cm wide, 5 cm in front of the foliage") {
    // A flat ellipsoid facing the camera: a leaf, not a branch.
    RayScene s;
    s.K = K;
    s.background_z = 0.85;
    s.ellipsoids.push_back({{0.0, 0.0, 0.8}, {0.08, 0.05, 0.003}, {40, 140, 60}});
    const Rendered r = render(s);
    const Segment3D along{{-0.05, 0.0, 0.797}, {0.05, 0.0, 0.797}, false};
    CHECK(line_stand_out_share(along, r.frame.depth_m, K, cfg) < cfg.min_share);
  }
  // Not caught: a line across a single fruit, whose sides are within the
  // far offset of its rim; fruit is kept out by the fruit mask instead.
}

TEST_CASE("a line hidden behind something nearer is not judged; one seen through is", "[line_support]") {
  const LineSupportConfig cfg;
  const Intrinsics K = centred_camera(640, 480, 615);
  const Segment3D line{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
  const cv::Mat leaf_in_front(K.height, K.width, CV_32FC1, cv::Scalar(0.6f));
  CHECK(line_stand_out_share(line, leaf_in_front, K, cfg) == -1.0);
  CHECK(keep_lines_standing_out({line}, leaf_in_front, K, cfg).size() == 1);
  const cv::Mat no_depth = cv::Mat::zeros(K.height, K.width, CV_32FC1);
  CHECK(line_stand_out_share(line, no_depth, K, cfg) == -1.0);
  // Nothing at the line's depth: the camera sees the wall behind it.
  const cv::Mat wall_behind(K.height, K.width, CV_32FC1, cv::Scalar(1.5f));
  CHECK(line_stand_out_share(line, wall_behind, K, cfg) == Approx(0.0));
  CHECK(keep_lines_standing_out({line}, wall_behind, K, cfg).empty());
}

TEST_CASE("depth holes beside a line on a dim wall are not what lies behind it", "[line_support]") {
  // A wall at the line's depth whose sensor drops 40% of the readings, at
  // random: single holes on both sides looked like a gap behind the line.
  const Intrinsics K = centred_camera(640, 480, 615);
  cv::Mat wall(K.height, K.width, CV_32FC1, cv::Scalar(1.2f));
  std::mt19937 rng(3);
  std::bernoulli_distribution dropped(0.4);
  for (int v = 0; v < wall.rows; ++v)
    for (int u = 0; u < wall.cols; ++u)
      if (dropped(rng)) wall.at<float>(v, u) = 0.f;
  const Segment3D on_wall{{-0.1, 0.0, 1.2}, {0.1, 0.02, 1.2}, false};
  LineSupportConfig cfg;
  const double windowed = line_stand_out_share(on_wall, wall, K, cfg);
  cfg.side_window_m = 0;  // one pixel per side
  const double one_pixel_probed = line_stand_out_share(on_wall, wall, K, cfg);
  cfg.dropout_probes = 0;  // and a hole always counts as behind
  const double one_pixel = line_stand_out_share(on_wall, wall, K, cfg);
  CAPTURE(windowed, one_pixel_probed, one_pixel);
  CHECK(windowed == Approx(0.0));
  CHECK(one_pixel > 0.1);  // about the chance that both sides of some offset are holes
  CHECK(one_pixel_probed < 0.02);  // the probes beyond the holes read the wall
}

// A depth image of the sky (no reading) with horizontal bands at depth z
// where |y| (metric, at that depth) lies in [lo, hi] for each band.
cv::Mat horizontal_bands(const Intrinsics& K, float z, const std::vector<std::pair<double, double>>& bands) {
  cv::Mat depth(K.height, K.width, CV_32FC1, cv::Scalar(0.f));
  for (int v = 0; v < depth.rows; ++v) {
    const double y = (v - K.cy) * z / K.fy;
    for (const auto& [lo, hi] : bands)
      if (std::abs(y) >= lo && std::abs(y) <= hi) depth.row(v).setTo(z);
  }
  return depth;
}

TEST_CASE("a line on a dark surface between dropouts does not stand out; a branch against the sky does",
          "[line_support]") {
  // A dark trunk at 1.5 m whose sensor drops the readings from 1.2 to 3.8 cm
  // on both sides of the line (both side offsets), the trunk's readings
  // beyond: the holes are no gap behind the line.
  const Intrinsics K = centred_camera(640, 480, 615);
  const cv::Mat trunk = horizontal_bands(K, 1.5f, {{0.0, 0.012}, {0.038, 1.0}});
  const Segment3D on_trunk{{-0.1, 0.0, 1.5}, {0.1, 0.0, 1.5}, false};
  LineSupportConfig cfg;
  const double with_probes = line_stand_out_share(on_trunk, trunk, K, cfg);
  cfg.dropout_probes = 0;  // the former rule: a hole always counts as behind
  const double holes_far = line_stand_out_share(on_trunk, trunk, K, cfg);
  CAPTURE(with_probes, holes_far);
  CHECK(with_probes < LineSupportConfig().min_share);
  CHECK(holes_far > 0.9);
  SECTION("a branch with a leaf 2 cm wide at its depth beside it, the sky beyond, still stands out") {
    const cv::Mat leafy = horizontal_bands(K, 1.0f, {{0.0, 0.01}, {0.025, 0.045}});
    const Segment3D axis{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
    CHECK(line_stand_out_share(axis, leafy, K, LineSupportConfig()) > 0.9);
  }
  SECTION("a branch in front of the same trunk, 50 cm behind it, stands out") {
    cv::Mat before = trunk.clone();
    const cv::Mat branch = horizontal_bands(K, 1.0f, {{0.0, 0.01}});
    branch.copyTo(before, branch > 0);
    const Segment3D axis{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
    CHECK(line_stand_out_share(axis, before, K, LineSupportConfig()) > 0.9);
  }
}

// A twig (4 mm radius) at 1.0 m along y = 0 and a thicker branch (1.2 cm)
// at 0.9 m beside it, covering both side offsets of the twig's check on one
// side; behind them a wall at z_wall (0: no reading), and with a second
// thick branch on the other side when both_sides.
Rendered twig_beside_branch(const Intrinsics& K, double z_wall, bool both_sides) {
  RayScene s;
  s.K = K;
  s.background_z = z_wall;
  s.cylinders.push_back({{-0.15, 0.0, 1.0}, {0.15, 0.0, 1.0}, 0.004, {60, 80, 100}});
  for (const double side : both_sides ? std::vector<double>{1.0, -1.0} : std::vector<double>{1.0})
    s.cylinders.push_back({{-0.15, side * 0.0234, 0.9}, {0.15, side * 0.0234, 0.9}, 0.012, {60, 80, 100}});
  return render(s);
}

TEST_CASE("a twig running behind a thicker branch stands out when the other side reads behind it",
          "[line_support]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const Segment3D twig{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
  LineSupportConfig cfg;
  const Rendered before_wall = twig_beside_branch(K, 1.6, false);
  const double nearer_counts = line_stand_out_share(twig, before_wall.frame.depth_m, K, cfg);
  cfg.nearer_side_counts = false;  // the former rule: both sides must read behind
  const double behind_only = line_stand_out_share(twig, before_wall.frame.depth_m, K, cfg);
  CAPTURE(nearer_counts, behind_only);
  CHECK(nearer_counts > 0.9);
  CHECK(behind_only < LineSupportConfig().min_share);
  cfg.nearer_side_counts = true;
  SECTION("a hole on the other side is no evidence") {
    const Rendered before_sky = twig_beside_branch(K, 0.0, false);
    CHECK(line_stand_out_share(twig, before_sky.frame.depth_m, K, cfg) < cfg.min_share);
  }
  SECTION("a surface seen between two nearer branches is seen through a gap") {
    const Rendered between = twig_beside_branch(K, 1.6, true);
    CHECK(line_stand_out_share(twig, between.frame.depth_m, K, cfg) < cfg.min_share);
  }
}

TEST_CASE("a line dropped by the depth check is reported with its share", "[line_support][explain]") {
  const LineSupportConfig cfg;
  const Intrinsics K = centred_camera(640, 480, 615);
  const cv::Mat wall(K.height, K.width, CV_32FC1, cv::Scalar(1.0f));
  const BranchFrame sky = branch_before_wall(K, 0.0);
  const Segment3D on_wall{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
  std::vector<DroppedLine> dropped;
  CHECK(keep_lines_standing_out({on_wall}, wall, K, cfg, &dropped).empty());
  REQUIRE(dropped.size() == 1);
  CHECK(dropped[0].check == DroppedLine::Check::StandsOut);
  CHECK(dropped[0].share < cfg.min_share);
  CHECK(dropped[0].line.p0_m == on_wall.p0_m);
  dropped.clear();
  CHECK(keep_lines_standing_out({sky.axis}, sky.r.frame.depth_m, K, cfg, &dropped).size() == 1);
  CHECK(dropped.empty());
}

TEST_CASE("line_support.enabled = false keeps every line", "[line_support]") {
  LineSupportConfig cfg;
  cfg.enabled = false;
  const Intrinsics K = centred_camera(640, 480, 615);
  const cv::Mat wall(K.height, K.width, CV_32FC1, cv::Scalar(1.0f));
  const Segment3D on_wall{{-0.1, 0.0, 1.0}, {0.1, 0.0, 1.0}, false};
  CHECK(keep_lines_standing_out({on_wall, on_wall}, wall, K, cfg).size() == 2);
}

TEST_CASE("a stand-out share is invariant to the sampling direction and under depth noise", "[line_support]") {
  const LineSupportConfig cfg;
  const Intrinsics K = centred_camera(640, 480, 615);
  BranchFrame bf = branch_before_wall(K, 1.4);
  std::mt19937 rng(7);
  add_depth_noise(bf.r.frame.depth_m, rng, 0.0045);
  const Segment3D reversed{bf.axis.p1_m, bf.axis.p0_m, false};
  const double forward = line_stand_out_share(bf.axis, bf.r.frame.depth_m, K, cfg);
  CHECK(forward > 0.8);
  CHECK(line_stand_out_share(reversed, bf.r.frame.depth_m, K, cfg) == Approx(forward).margin(0.1));
}

namespace {

FruitBlob blob_from(const cv::Mat& mask, double depth_m) {
  FruitBlob b;
  b.type = FruitType::Orange;
  b.mask = mask;
  b.bbox = cv::boundingRect(mask);
  b.area_px = cv::countNonZero(mask);
  b.depth_median_m = depth_m;
  return b;
}

}  // namespace

TEST_CASE("only fruit-shaped candidates are kept out of the branch mask", "[line_support][branch]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const FruitSegmentationConfig fruit;
  // At 1 m an orange (profile diameter) is about 46 px across.
  cv::Mat strip = cv::Mat::zeros(K.height, K.width, CV_8UC1), disc = strip.clone(), target = strip.clone();
  cv::line(strip, {100, 100}, {300, 160}, 255, 8);      // a light-brown branch, 8 px wide
  cv::circle(disc, {450, 300}, 20, 255, cv::FILLED);   // a fruit, 40 px across
  cv::line(target, {100, 400}, {200, 400}, 255, 8);    // a thin sliver: the target itself
  const std::vector<FruitBlob> candidates{blob_from(strip, 1.0), blob_from(disc, 1.0)};
  const FruitBlob tb = blob_from(target, 1.0);

  const cv::Mat out = fruit_pixels_for_branches(tb, candidates, K, fruit, 0.4);
  CHECK(cv::countNonZero(out & strip) == 0);
  CHECK(cv::countNonZero(out & disc) == cv::countNonZero(disc));
  CHECK(cv::countNonZero(out & target) == cv::countNonZero(target));
  SECTION("0 keeps every candidate out, as before") {
    const cv::Mat all = fruit_pixels_for_branches(tb, candidates, K, fruit, 0.0);
    CHECK(cv::countNonZero(all) == cv::countNonZero(strip | disc | target));
  }
  SECTION("the rule is metric: the same strip seen from 5 m is as wide as a fruit there") {
    const std::vector<FruitBlob> far{blob_from(strip, 5.0)};
    CHECK(cv::countNonZero(fruit_pixels_for_branches(tb, far, K, fruit, 0.4) & strip) == cv::countNonZero(strip));
  }
}

TEST_CASE("a sample step of zero, or far under a millimetre, still judges the line", "[line_support]") {
  // A config may set any number: a zero step is the default 1 cm, and one
  // under 1 mm samples at 1 mm (a finite loop with the same verdict).
  const Intrinsics K = centred_camera(640, 480, 615);
  const BranchFrame sky = branch_before_wall(K, 0.0);
  LineSupportConfig cfg;
  const double ref = line_stand_out_share(sky.axis, sky.r.frame.depth_m, K, cfg);
  REQUIRE(ref > 0.9);
  cfg.sample_step_m = 0;
  CHECK(line_stand_out_share(sky.axis, sky.r.frame.depth_m, K, cfg) == Approx(ref));
  cfg.sample_step_m = 1e-12;
  CHECK(line_stand_out_share(sky.axis, sky.r.frame.depth_m, K, cfg) > 0.9);
}
