// Sec. IV-A/IV-B/V-A on analytic scenes: a fruit with a bar across it is
// found, completed (ellipse, Hypothesis 2) and seen as occluded, with O_f
// pointing at the bar.
#include <cmath>

#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kOrange{20, 130, 240};
const cv::Vec3b kBark{62, 78, 96};

RayScene fruit_with_bar(double bar_dy_m, double bar_radius_m) {
  RayScene s;
  s.background_z = 1.6;
  s.ellipsoids.push_back({{0.02, -0.01, 0.62}, {0.038, 0.038, 0.036}, kOrange});
  // A horizontal branch in front of the fruit, offset vertically.
  const double y = -0.01 + bar_dy_m * 0.55 / 0.62;
  s.cylinders.push_back({{-0.25, y, 0.55}, {0.25, y, 0.55}, bar_radius_m, kBark});
  return s;
}

cv::Mat whole_fruit_mask(RayScene s) {
  s.cylinders.clear();
  const Rendered r = render(s);
  return r.ids == 0;
}

}  // namespace

TEST_CASE("a fruit with a bar across it is occluded; O_f points at the bar; completion IoU >= 0.9", "[fruit]") {
  for (double dy : {0.018, -0.018}) {
    const RayScene s = fruit_with_bar(dy, 0.012);
    const Rendered r = render(s);
    PipelineConfig cfg;
    EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    REQUIRE(res.fruit.has_value());
    CHECK(res.fruit->type == FruitType::Orange);
    CHECK(res.fruit->occluded);
    // The bar is below (dy > 0, +v) or above: O_f must point there within 10 degrees.
    const Eigen::Vector2d expected(0.0, dy > 0 ? 1.0 : -1.0);
    const double angle = std::acos(std::clamp(res.fruit->view_gradient.dot(expected), -1.0, 1.0)) * 180.0 / M_PI;
    CHECK(angle < 10.0);
    const double completion_iou = iou(res.fruit->mask_full, whole_fruit_mask(s));
    CHECK(completion_iou >= 0.9);
  }
}

TEST_CASE("an unoccluded fruit is not occluded and its completion is the fruit itself", "[fruit]") {
  RayScene s = fruit_with_bar(0.0, 0.01);
  s.cylinders.clear();
  const Rendered r = render(s);
  PipelineConfig cfg;
  const PipelineResult res = run_pipeline(r.frame, cfg, EllipseCompletion(cfg.ellipse));
  REQUIRE(res.fruit.has_value());
  CHECK_FALSE(res.fruit->occluded);
  CHECK(res.status == Status::NotOccluded);
  CHECK(iou(res.fruit->mask_full, r.ids == 0) >= 0.95);
}

TEST_CASE("no fruit-coloured pixels give status no_fruit", "[fruit]") {
  RayScene s;
  s.background_z = 1.2;
  s.cylinders.push_back({{-0.2, 0.0, 0.6}, {0.2, 0.05, 0.6}, 0.01, kBark});
  const Rendered r = render(s);
  PipelineConfig cfg;
  const PipelineResult res = run_pipeline(r.frame, cfg, EllipseCompletion(cfg.ellipse));
  CHECK(res.status == Status::NoFruit);
  CHECK_FALSE(res.fruit.has_value());
  CHECK_FALSE(res.push.has_value());
}

TEST_CASE("the ellipse fit ignores the boundary shared with an occluder", "[completion]") {
  // A circle of radius 40 px cut by a bar: the cut edge is next to the
  // occluder and must not flatten the fit.
  cv::Mat full = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::circle(full, {100, 100}, 40, 255, cv::FILLED);
  cv::Mat occ = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::rectangle(occ, cv::Rect(0, 105, 200, 30), 255, cv::FILLED);
  CompletionInput in;
  in.visible_mask = full & ~occ;
  in.occluder_mask = occ;
  in.expected_diameter_px = 80;
  const CompletionOutput out = EllipseCompletion().complete(in);
  CHECK(iou(out.full_mask, full) >= 0.93);
  // Without the occluder information the cut edge is taken as silhouette.
  in.occluder_mask = cv::Mat();
  const CompletionOutput naive = EllipseCompletion().complete(in);
  CHECK(iou(naive.full_mask, full) < iou(out.full_mask, full));
}

TEST_CASE("an empty visible mask completes to an empty mask", "[completion]") {
  CompletionInput in;
  in.visible_mask = cv::Mat::zeros(56, 56, CV_8UC1);
  const CompletionOutput out = EllipseCompletion().complete(in);
  CHECK(cv::countNonZero(out.full_mask) == 0);
}

namespace {

// A learnt completion that overshoots or not: a disc of `scale` times the
// expected fruit diameter around the visible part's centroid.
class DiscCompletion : public CompletionEstimator {
 public:
  explicit DiscCompletion(double scale) : scale_(scale) {}
  std::string name() const override { return "disc"; }
  CompletionOutput complete(const CompletionInput& in) const override {
    CompletionOutput out;
    out.full_mask = cv::Mat::zeros(in.visible_mask.size(), CV_8UC1);
    const cv::Moments m = cv::moments(in.visible_mask, true);
    if (m.m00 <= 0) return out;
    const cv::Point c(static_cast<int>(std::lround(m.m10 / m.m00)), static_cast<int>(std::lround(m.m01 / m.m00)));
    cv::circle(out.full_mask, c, static_cast<int>(std::lround(0.5 * scale_ * in.expected_diameter_px)), 255, cv::FILLED);
    return out;
  }

 private:
  double scale_;
};

}  // namespace

TEST_CASE("the size guard replaces a completion outside the profile's plausible range by the ellipse", "[completion]") {
  // The orange is 76 mm across; the orange profile allows 55-110 mm.
  const RayScene s = fruit_with_bar(0.018, 0.012);
  const Rendered r = render(s);
  const double true_d = 2 * 0.038;
  PipelineConfig cfg;
  const PipelineResult ellipse = run_pipeline(r.frame, cfg, EllipseCompletion(cfg.ellipse));
  REQUIRE(ellipse.fruit.has_value());

  // Twice a fruit's size (about 150 mm): the ellipse's completion instead.
  const DiscCompletion overshoot(2.0);
  const PipelineResult guarded = run_pipeline(r.frame, cfg, overshoot);
  REQUIRE(guarded.fruit.has_value());
  CHECK(std::abs(guarded.fruit->size_m.maxCoeff() - true_d) / true_d < 0.1);
  CHECK(iou(guarded.fruit->mask_full, ellipse.fruit->mask_full) > 0.99);

  // Without the guard the overshoot stays (the depth sphere's silhouette,
  // which would cut it too, off: this is the guard's case).
  cfg.completion_guard.enabled = false;
  cfg.sphere_completion.enabled = false;
  const PipelineResult unguarded = run_pipeline(r.frame, cfg, overshoot);
  REQUIRE(unguarded.fruit.has_value());
  CHECK(unguarded.fruit->size_m.maxCoeff() > 1.8 * true_d);

  // Inside the plausible range (about 100 mm here) the estimator's own mask
  // is kept: the guard does not judge completions, only implausible sizes.
  cfg.completion_guard.enabled = true;
  const PipelineResult in_range = run_pipeline(r.frame, cfg, DiscCompletion(1.3));
  REQUIRE(in_range.fruit.has_value());
  const double d = in_range.fruit->size_m.maxCoeff();
  CHECK(d > 1.2 * true_d);
  CHECK(d < cfg.fruit.orange.max_diameter_m);

  // Just beyond the range (about 112 mm): replaced, unless a tolerance of
  // a share of the bound (the former 0.1) lets it pass.
  const DiscCompletion just_beyond(1.45);
  const PipelineResult beyond = run_pipeline(r.frame, cfg, just_beyond);
  REQUIRE(beyond.fruit.has_value());
  CHECK(std::abs(beyond.fruit->size_m.maxCoeff() - true_d) / true_d < 0.1);
  cfg.completion_guard.size_tolerance = 0.1;
  const PipelineResult tolerated = run_pipeline(r.frame, cfg, just_beyond);
  REQUIRE(tolerated.fruit.has_value());
  CHECK(tolerated.fruit->size_m.maxCoeff() > cfg.fruit.orange.max_diameter_m);
}

TEST_CASE("free space: a completion leaves the pixels where the camera sees past the fruit, not occluders or holes",
          "[completion]") {
  // A disc 1.4 times the fruit across, inside the plausible range, spills over
  // the background (1.6 m, behind the fruit at 0.62 m) and over the branch in
  // front. The left half of the background has no depth reading.
  const RayScene s = fruit_with_bar(0.018, 0.012);
  Rendered r = render(s);
  const cv::Mat background = r.ids == -1;
  cv::Mat left = cv::Mat::zeros(background.size(), CV_8UC1);
  left(cv::Rect(0, 0, left.cols / 2, left.rows)).setTo(255);
  r.frame.depth_m.setTo(0, background & left);
  PipelineConfig cfg;
  const DiscCompletion spill(1.4);
  const PipelineResult res = run_pipeline(r.frame, cfg, spill);
  REQUIRE(res.fruit.has_value());
  const cv::Mat& full = res.fruit->mask_full;
  CHECK(cv::countNonZero(full & background & ~left) == 0);  // seen past the fruit: not fruit
  CHECK(cv::countNonZero(full & background & left) > 0);    // no reading there: unknown, kept
  CHECK(cv::countNonZero(full & (r.ids == 1000)) > 0);      // the branch in front: kept
  // The fruit's own hidden part, under the branch, stays.
  const cv::Mat whole = whole_fruit_mask(s);
  CHECK(cv::countNonZero(whole & full) >= 0.95 * cv::countNonZero(whole));
  cfg.free_space.enabled = false;
  const PipelineResult off = run_pipeline(r.frame, cfg, spill);
  REQUIRE(off.fruit.has_value());
  CHECK(cv::countNonZero(off.fruit->mask_full & background & ~left) > 0);
}
