// Shape evidence of Sec. IV-A's candidates: a ripe-coloured blob whose depth
// a plane fits better than a sphere (lit bark, a stem) is no fruit, and a
// few readings on a fruit cannot say flat (docs/method.md, "Ripe-coloured
// blobs that are flat").
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_shape.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kRedApple{40, 35, 190};
const cv::Vec3b kSunlitBark{40, 110, 200};  // orange-brown (OpenCV hue ~13): inside the orange window

// A short piece of sunlit bark beside an apple, both at about 0.9 m.
Rendered bark_and_apple() {
  RayScene s;
  s.K = d435();
  s.background_z = 2.0;
  s.cylinders.push_back({Eigen::Vector3d(-0.12, -0.03, 0.9), Eigen::Vector3d(-0.09, 0.03, 0.9), 0.012, kSunlitBark});
  s.ellipsoids.push_back({backproject(s.K, 420, 240, 0.9), {0.036, 0.036, 0.036}, kRedApple});
  return render(s);
}

int candidates_on(const std::vector<FruitBlob>& cands, const cv::Mat& ids, int object) {
  int n = 0;
  for (const auto& b : cands)
    if (cv::countNonZero(b.mask & (ids == object)) > 0.5 * b.area_px) ++n;
  return n;
}

}  // namespace

TEST_CASE("a piece of sunlit bark in a ripe window is dropped as flatter than a sphere", "[fruit][shape]") {
  const Rendered r = bark_and_apple();
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  FruitSegmentationConfig cfg;
  REQUIRE_FALSE(cfg.shape.reject_non_spheres);  // the rule holds without the stricter test
  const auto cands = segment_fruit_candidates(hsv, r.frame.depth_m, r.frame.K, cfg, std::nullopt, 64);
  CHECK(candidates_on(cands, r.ids, 1000) == 0);
  CHECK(candidates_on(cands, r.ids, 0) == 1);
  // With the rule off the bark is a candidate.
  cfg.shape.flat_sphere_vs_plane = 0;
  const auto all = segment_fruit_candidates(hsv, r.frame.depth_m, r.frame.K, cfg, std::nullopt, 64);
  CHECK(candidates_on(all, r.ids, 1000) == 1);
  CHECK(candidates_on(all, r.ids, 0) == 1);
}

TEST_CASE("a few depth readings on a blob cannot say it is flat", "[fruit][shape]") {
  const Rendered r = bark_and_apple();
  const cv::Mat bark = r.ids == 1000;
  const cv::Rect box = cv::boundingRect(bark);
  const FruitSegmentationConfig cfg;
  const FruitProfile& orange = profile_for(cfg, FruitType::Orange);
  const ShapeEvidence full = fruit_shape_evidence(bark, r.frame.depth_m, box, r.frame.K, 0.9, orange, cfg.shape);
  REQUIRE(full.judged);
  CHECK(full.flat);
  // A third of the rows keep their readings: enough to judge, too few for "flat".
  cv::Mat sparse = r.frame.depth_m.clone();
  for (int v = 0; v < sparse.rows; ++v)
    if (v % 3) sparse.row(v).setTo(0);
  const ShapeEvidence few = fruit_shape_evidence(bark, sparse, box, r.frame.K, 0.9, orange, cfg.shape);
  REQUIRE(few.judged);
  CHECK(few.fit.rms_m > cfg.shape.flat_sphere_vs_plane * few.fit.plane_rms_m);
  CHECK_FALSE(few.flat);
}
