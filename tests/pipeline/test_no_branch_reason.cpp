// Why no branch (docs/method.md, "Why no branch"): the diagnosis that
// status no_branch carries, on hand-made masks and on a rendered crop whose
// branch is nearer than a time-of-flight camera's range.
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/no_branch_reason.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// A fruit of radius 30 px at (100, 100) in a 200x200 frame, its right half
// hidden; the depth reads 1 m everywhere.
struct HalfHidden {
  FruitEstimate fruit;
  cv::Mat depth_m = cv::Mat(200, 200, CV_32FC1, cv::Scalar(1.0f));
  cv::Mat hidden;
  HalfHidden() {
    fruit.mask_full = cv::Mat::zeros(200, 200, CV_8UC1);
    cv::circle(fruit.mask_full, cv::Point(100, 100), 30, 255, cv::FILLED);
    fruit.mask_visible = fruit.mask_full.clone();
    fruit.mask_visible(cv::Rect(100, 0, 100, 200)).setTo(0);
    hidden = fruit.mask_full & ~fruit.mask_visible;
  }
};

}  // namespace

TEST_CASE("the diagnosis of no_branch names an occluder without depth, a fruit without depth, or the lines",
          "[no_branch]") {
  HalfHidden h;
  const std::vector<Segment3D> none;
  const std::vector<Segment3D> one{{Eigen::Vector3d(0, -0.1, 0.9), Eigen::Vector3d(0, 0.1, 0.9)}};
  // Depth over the hidden half: the lines decide.
  CHECK(diagnose_no_branch(h.fruit, h.depth_m, none) == NoBranchReason::NoLines);
  CHECK(diagnose_no_branch(h.fruit, h.depth_m, one) == NoBranchReason::NoneInFront);
  // Holes over 40 % of the hidden half: still the lines.
  cv::Mat d = h.depth_m.clone();
  d(cv::Rect(100, 0, 12, 200)).setTo(0.0f, h.hidden(cv::Rect(100, 0, 12, 200)));
  const double unread = cv::countNonZero(h.hidden & (d == 0)) / double(cv::countNonZero(h.hidden));
  REQUIRE(unread > 0.3);
  REQUIRE(unread < kHiddenWithoutDepthShare);
  CHECK(diagnose_no_branch(h.fruit, d, one) == NoBranchReason::NoneInFront);
  // The whole hidden half unread, the visible half read: the occluder.
  d = h.depth_m.clone();
  d.setTo(0.0f, h.hidden);
  CHECK(diagnose_no_branch(h.fruit, d, none) == NoBranchReason::OccluderWithoutDepth);
  CHECK(diagnose_no_branch(h.fruit, d, one) == NoBranchReason::OccluderWithoutDepth);
  // A NaN is no reading either.
  d = h.depth_m.clone();
  d.setTo(std::numeric_limits<float>::quiet_NaN(), h.hidden);
  CHECK(diagnose_no_branch(h.fruit, d, one) == NoBranchReason::OccluderWithoutDepth);
  // Neither half read: the fruit itself.
  d = cv::Mat::zeros(200, 200, CV_32FC1);
  CHECK(diagnose_no_branch(h.fruit, d, one) == NoBranchReason::FruitWithoutDepth);
  // Preconditions.
  CHECK_THROWS_AS(diagnose_no_branch(h.fruit, cv::Mat(100, 100, CV_32FC1, cv::Scalar(1.0f)), none),
                  std::invalid_argument);
  CHECK_THROWS_AS(diagnose_no_branch(h.fruit, cv::Mat(200, 200, CV_64FC1, cv::Scalar(1.0)), none),
                  std::invalid_argument);
}

TEST_CASE("a branch nearer than the sensor's range gives no_branch with occluder_without_depth; read, it is pushed",
          "[no_branch]") {
  // A 240x240 crop of a 1920x1080 time-of-flight frame (fx 917): an apple at
  // 0.62 m, a branch across it at 0.46 m, under the sensor's 0.5 m range.
  RayScene s;
  s.K = centred_camera(240, 240, 917);
  s.background_z = 1.6;
  const cv::Vec3b red{40, 30, 185};
  const cv::Vec3b bark{62, 78, 96};
  s.ellipsoids.push_back({{0.0, 0.0, 0.62}, {0.036, 0.036, 0.036}, red});
  s.cylinders.push_back({{-0.12, -0.10, 0.46}, {0.12, 0.10, 0.46}, 0.008, bark});
  Rendered rd = render(s);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult read = run_pipeline(rd.frame, cfg, ellipse);
  CHECK(read.status == Status::Ok);
  CHECK(read.no_branch_reason == NoBranchReason::None);
  rd.frame.depth_m.setTo(0.0f, rd.ids == 1000);  // nearer than the range: no reading
  const PipelineResult unread = run_pipeline(rd.frame, cfg, ellipse);
  REQUIRE(unread.fruit);
  CHECK(chosen_object(unread, rd.ids, {0}) == 0);
  CHECK(unread.status == Status::NoBranch);
  CHECK(unread.no_branch_reason == NoBranchReason::OccluderWithoutDepth);
}
