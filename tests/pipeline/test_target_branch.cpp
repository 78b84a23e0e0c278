// Target choice, step 5 (docs/method.md, "Target choice"): the method is for
// fruit a branch hides, so a candidate whose hidden part a branch line
// crosses in front of it is preferred (target.branch_weight; 1 gives the
// rule without it).
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/line_decision.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// A fruit of radius 30 px at (100, 100) on a 200x200 camera (f = 200 px,
// centre depth 1 m): the completed disc, its left half visible.
FruitEstimate half_hidden_fruit(const Intrinsics& K) {
  FruitEstimate e;
  e.mask_full = cv::Mat::zeros(K.height, K.width, CV_8UC1);
  cv::circle(e.mask_full, cv::Point(100, 100), 30, 255, cv::FILLED);
  e.mask_visible = e.mask_full.clone();
  e.mask_visible(cv::Rect(100, 0, 100, K.height)).setTo(0);
  e.center_px = {100, 100};
  e.center_m = backproject(K, 100, 100, 1.0);
  e.size_px = {61, 61};
  e.occluded = true;
  return e;
}

// A vertical 3D segment whose projection is the image column u, at depth z.
Segment3D column(const Intrinsics& K, double u, double z) {
  return {backproject(K, u, 20, z), backproject(K, u, 180, z)};
}

// Two occluded apples on a 640x480 camera (f = 600 px) at 1 m: apple 0 at
// the image centre, a leaf of its size over its lower part; apple 1
// off-centre (u = 416), a branch in front across its right part.
Rendered two_occluded_apples() {
  RayScene s;
  s.K = centred_camera(640, 480, 600);
  s.background_z = 2.5;
  const cv::Vec3b red{40, 30, 185};
  const cv::Vec3b leaf{40, 120, 50};
  const cv::Vec3b bark{62, 78, 96};
  s.ellipsoids.push_back({{0.0, 0.0, 1.0}, {0.038, 0.038, 0.038}, red});
  s.ellipsoids.push_back({{0.0, 0.03, 0.93}, {0.035, 0.02, 0.004}, leaf});
  s.ellipsoids.push_back({{0.16, -0.01, 1.0}, {0.038, 0.038, 0.038}, red});
  s.cylinders.push_back({{0.175, -0.35, 0.92}, {0.175, 0.30, 0.92}, 0.010, bark});
  return render(s);
}

}  // namespace

TEST_CASE("a line crossing a fruit's hidden half in front of it counts its chord; behind it or over the visible half, nothing",
          "[target][branch]") {
  const Intrinsics K = centred_camera(200, 200, 200);
  const FruitEstimate e = half_hidden_fruit(K);
  // The column u = 115 crosses the disc in a chord of 2 sqrt(30^2 - 15^2) = 52 px.
  const int in_front = hidden_pixels_crossed({column(K, 115, 0.9)}, e, K);
  CHECK(in_front >= 48);
  CHECK(in_front <= 56);
  CHECK(hidden_pixels_crossed({column(K, 115, 1.1)}, e, K) == 0);  // behind the centre
  CHECK(hidden_pixels_crossed({column(K, 85, 0.9)}, e, K) == 0);   // over the visible half
  CHECK(hidden_pixels_crossed({column(K, 150, 0.9)}, e, K) == 0);  // beside the fruit
  // A line from just in front of the camera centre projects far beyond the
  // image: it is sampled over a bounded length, and counts nothing here.
  const Segment3D from_lens{Eigen::Vector3d(1e-3, 0, 1e-6), backproject(K, 115, 100, 0.9)};
  INFO("from the lens: " << hidden_pixels_crossed({from_lens}, e, K));
  // It crosses the hidden half from u = 130 to 115: about 16 pixels.
  CHECK(hidden_pixels_crossed({from_lens}, e, K) >= 12);
  CHECK(hidden_pixels_crossed({from_lens}, e, K) <= 20);
  // The longest crossing over several lines.
  CHECK(hidden_pixels_crossed({column(K, 150, 0.9), column(K, 115, 0.9), column(K, 125, 0.9)}, e, K) == in_front);
}

TEST_CASE("of two occluded apples the one a branch hides is the target, the more central one without the branch rule",
          "[target][branch]") {
  const Rendered rd = two_occluded_apples();
  PipelineConfig cfg;
  const EllipseCompletion ellipse(cfg.ellipse);
  auto target_id = [&](const PipelineConfig& c) { return chosen_object(run_pipeline(rd.frame, c, ellipse), rd.ids, {0, 2}); };
  // Apple 0 holds the image centre pixel; the branch rule alone is tested.
  cfg.target.centre_weight = 1.0;
  CHECK(target_id(cfg) == 2);
  const PipelineResult r = run_pipeline(rd.frame, cfg, ellipse);
  CHECK(r.status == Status::Ok);
  cfg.target.branch_weight = 1.0;  // the rule before step 5
  CHECK(target_id(cfg) == 0);
}

TEST_CASE("the apple at the image centre is the target over an occluded one beside it; without the centre rule it is not",
          "[target][centre]") {
  // A crop around a detection: the detected apple, unoccluded, at the
  // centre pixel; a neighbour beside it, nearer and half hidden by a leaf.
  RayScene s;
  s.K = centred_camera(240, 240, 917);
  s.K.cx = -300.5, s.K.cy = 180.5;  // a crop off the full frame's centre
  s.background_z = 2.0;
  const cv::Vec3b red{40, 30, 185};
  const cv::Vec3b leaf{40, 120, 50};
  s.ellipsoids.push_back({backproject(s.K, 120, 120, 1.0), {0.036, 0.036, 0.036}, red});
  const Eigen::Vector3d n = backproject(s.K, 180, 140, 0.85);
  s.ellipsoids.push_back({n, {0.04, 0.04, 0.04}, red});
  s.ellipsoids.push_back({n + Eigen::Vector3d(0.0, 0.025, -0.05), {0.045, 0.022, 0.003}, leaf});
  const Rendered rd = render(s);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  auto target_id = [&](const PipelineConfig& c) { return chosen_object(run_pipeline(rd.frame, c, ellipse), rd.ids, {0, 1}); };
  CHECK(target_id(cfg) == 0);
  cfg.target.centre_weight = 1.0;
  CHECK(target_id(cfg) == 1);
}

TEST_CASE("the result lists the ranked candidates: one chosen, the highest score, its weights flagged; none with a named pixel",
          "[target][explain]") {
  const Rendered rd = two_occluded_apples();
  PipelineConfig cfg;
  cfg.target.centre_weight = 1.0;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult r = run_pipeline(rd.frame, cfg, ellipse);
  REQUIRE(r.candidates.size() >= 2);
  int chosen = 0;
  double best = 0;
  for (const CandidateScore& c : r.candidates) best = std::max(best, c.score);
  for (const CandidateScore& c : r.candidates) {
    if (!c.chosen) continue;
    ++chosen;
    CHECK(c.score == best);
    CHECK(c.occluded);
    CHECK(c.branch_crossed);  // apple 1, behind the branch
    // Its box is the result's visible fruit's.
    REQUIRE(r.fruit);
    CHECK((c.bbox & cv::boundingRect(r.fruit->mask_visible)).area() > 0);
    CHECK(c.center_px.x() > 400);  // apple 1 projects at u = 320 + 600 * 0.16 = 416
  }
  CHECK(chosen == 1);
  // Without step 5 no candidate carries the branch weight.
  PipelineConfig no_branch = cfg;
  no_branch.target.branch_weight = 1.0;
  for (const CandidateScore& c : run_pipeline(rd.frame, no_branch, ellipse).candidates) CHECK_FALSE(c.branch_crossed);
  // The caller named the target: no ranking.
  PipelineConfig named = cfg;
  named.target_px = Eigen::Vector2d(320, 240);
  CHECK(run_pipeline(rd.frame, named, ellipse).candidates.empty());
}
