// Branch pixels from depth ridges beside colour (branch_depth.hpp,
// docs/method.md "Branch depth ridges"): the two-sided ridge test in metres
// (holes, margins), the shape filter (fruit and wide parts out, a branch
// touching them kept), and a dim dusk frame whose background is bark-coloured:
// its occluding branch is recalled (coverage rule of docs/format.md) with the
// depth evidence, and every line lies on it. The branch stages filter a
// copy of the depth: the frame stays as read.
#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_depth.hpp"
#include "pipeline/branch_segmentation.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/line_coverage.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// A horizontal bar `width_m` wide at z_bar in front of a plane at z_back
// (0 = no reading), rows centred on the image.
cv::Mat bar_depth(const Intrinsics& K, double width_m, float z_bar, float z_back) {
  cv::Mat z(K.height, K.width, CV_32FC1, cv::Scalar(z_back));
  const int half = static_cast<int>(std::lround(0.5 * width_m * K.fy / z_bar));
  z.rowRange(K.height / 2 - half, K.height / 2 + half + 1).setTo(z_bar);
  return z;
}

// Coverage (support/line_coverage.hpp); and the share of lines lying on the branch.
double share_on_branch(const std::vector<Segment3D>& lines, const Cylinder& c) {
  if (lines.empty()) return 0.0;
  int on = 0;
  for (const auto& l : lines) {
    const double len = (l.p1_m - l.p0_m).norm();
    const int n = static_cast<int>(std::floor(len / 0.01)) + 1;
    int t = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = l.p0_m + (l.p1_m - l.p0_m) * std::min(1.0, i * 0.01 / std::max(len, 1e-9));
      if (point_segment_distance<3>(p, c.a, c.b) < 0.03 && line_angle(l.p1_m - l.p0_m, c.b - c.a) < 15 * M_PI / 180) ++t;
    }
    if (2 * t >= n) ++on;
  }
  return double(on) / double(lines.size());
}

}  // namespace

TEST_CASE("a thin bar in front of a plane is a depth ridge, the plane is not", "[branch_depth]") {
  const Intrinsics K;
  const BranchDepthConfig cfg;
  const cv::Mat z = bar_depth(K, 0.02, 0.7f, 1.2f);
  const cv::Mat ridge = depth_ridges(z, K, 2.0, cfg);
  const cv::Mat on_bar = z < 1.0f;
  CHECK(cv::countNonZero(ridge & on_bar) > 0.9 * cv::countNonZero(on_bar));
  CHECK(cv::countNonZero(ridge & ~on_bar) == 0);
  // Beyond max_depth_m nothing is a ridge.
  CHECK(cv::countNonZero(depth_ridges(z, K, 0.6, cfg)) == 0);
  // Less than the margin in front: a texture bump, not a branch.
  CHECK(cv::countNonZero(depth_ridges(bar_depth(K, 0.02, 1.19f, 1.2f), K, 2.0, cfg)) == 0);
}

TEST_CASE("depth holes behind a bar count as far only when holes_are_far", "[branch_depth]") {
  const Intrinsics K;
  BranchDepthConfig cfg;
  const cv::Mat z = bar_depth(K, 0.02, 0.7f, 0.0f);  // sky: no reading behind the bar
  CHECK(cv::countNonZero(depth_ridges(z, K, 2.0, cfg)) > 0);
  cfg.holes_are_far = false;
  CHECK(cv::countNonZero(depth_ridges(z, K, 2.0, cfg)) == 0);
  // A pixel without a reading is never a ridge itself.
  cfg.holes_are_far = true;
  const cv::Mat none(K.height, K.width, CV_32FC1, cv::Scalar(0));
  CHECK(cv::countNonZero(depth_ridges(none, K, 2.0, cfg)) == 0);
}

TEST_CASE("the shape filter drops fruit-sized discs and wide parts, keeps a branch touching them", "[branch_depth]") {
  const Intrinsics K;
  const BranchDepthConfig cfg;
  const float z = 0.7f;
  cv::Mat depth(K.height, K.width, CV_32FC1, cv::Scalar(z));
  const double px_per_m = K.fx / z;
  cv::Mat mask = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  // A 2 cm branch 40 cm long, a 7.5 cm fruit disc touching it, and a free disc.
  const int branch_half = static_cast<int>(std::lround(0.01 * px_per_m));
  cv::line(mask, {100, 240}, {100 + static_cast<int>(0.4 * px_per_m), 240}, cv::Scalar(255), 2 * branch_half + 1);
  const int fruit_r = static_cast<int>(std::lround(0.0375 * px_per_m));
  cv::circle(mask, {250, 240 + branch_half + fruit_r}, fruit_r, cv::Scalar(255), cv::FILLED);
  cv::circle(mask, {500, 100}, fruit_r, cv::Scalar(255), cv::FILLED);
  keep_branch_shaped(mask, depth, K, cfg);
  CHECK(mask.at<uchar>(240, 120) == 255);          // the branch, away from the fruit
  CHECK(mask.at<uchar>(240, 380) == 255);          // and beyond it
  CHECK(mask.at<uchar>(240 + branch_half + fruit_r, 250) == 0);  // the touching fruit's centre
  CHECK(cv::countNonZero(mask(cv::Rect(500 - fruit_r, 100 - fruit_r, 2 * fruit_r, 2 * fruit_r))) == 0);
}

TEST_CASE("a dim dusk frame with a bark-coloured background recalls its occluding branch", "[branch_depth][lines]") {
  // Dusk: everything dim and brownish; the background wall has bark's colour.
  RayScene s;
  s.background = {28, 38, 50};
  s.background_z = 1.1;
  const cv::Vec3b bark{34, 44, 58};
  const Cylinder occluder{{-0.20, 0.05, 0.56}, {0.20, -0.03, 0.58}, 0.012, bark};
  s.cylinders = {occluder};
  s.ellipsoids.push_back({{0.0, 0.03, 0.64}, {0.038, 0.038, 0.036}, {20, 24, 120}});  // a dim red apple behind it
  Rendered r = render(s);
  cv::Mat noise(r.frame.bgr.size(), CV_8UC3);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
  cv::add(r.frame.bgr, noise, r.frame.bgr);

  PipelineConfig cfg;
  const EllipseCompletion completion(cfg.ellipse);
  const PipelineResult with_depth = run_pipeline(r.frame, cfg, completion);
  INFO("lines with depth: " << with_depth.lines.size());
  CHECK(branch_coverage(with_depth.lines, occluder) >= 0.5);
  CHECK(share_on_branch(with_depth.lines, occluder) == Approx(1.0));

  // The printed colour-only rule takes the bark-coloured wall for branches.
  cfg.branch_depth.enabled = false;
  const PipelineResult colour_only = run_pipeline(r.frame, cfg, completion);
  INFO("lines colour only: " << colour_only.lines.size());
  CHECK(share_on_branch(colour_only.lines, occluder) < 0.5);
}

TEST_CASE("the pipeline leaves the frame's depth as read, so a second run gives the same lines", "[branch_depth][pipeline]") {
  RayScene s;
  s.K = centred_camera(320, 240, 300);
  s.background_z = 2.0;
  s.ellipsoids.push_back({{0.0, 0.0, 0.8}, {0.038, 0.038, 0.038}, cv::Vec3b{40, 30, 185}});
  s.cylinders.push_back({{-0.3, -0.02, 0.7}, {0.3, 0.03, 0.72}, 0.010, cv::Vec3b{62, 78, 96}});
  Rendered rd = render(s);
  std::mt19937 rng(7);
  add_depth_noise(rd.frame.depth_m, rng, 0.004);
  const cv::Mat before = rd.frame.depth_m.clone();
  PipelineConfig cfg;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult first = run_pipeline(rd.frame, cfg, ellipse);
  CHECK(cv::countNonZero(rd.frame.depth_m != before) == 0);
  const PipelineResult second = run_pipeline(rd.frame, cfg, ellipse);
  REQUIRE(first.lines.size() == second.lines.size());
  for (size_t i = 0; i < first.lines.size(); ++i) {
    CHECK((first.lines[i].p0_m - second.lines[i].p0_m).norm() == 0);
    CHECK((first.lines[i].p1_m - second.lines[i].p1_m).norm() == 0);
  }
}
