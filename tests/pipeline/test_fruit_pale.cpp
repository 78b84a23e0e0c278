// A fruit that reads paler than every ripe profile's saturation floor
// (against a bright sky, under veiling glare), or darker than its value
// floor (an underexposed frame): when the search finds no fruit, or none at
// a named pixel, it runs once more with the floors relaxed
// (fruit.pale_sat_floor_scale, docs/method.md "Pale fruit"; fruit.dark_search,
// "Dark frames").
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// An orange of colour `fruit_bgr` at depth z before a background (no depth
// when background_z is 0: the sky), a branch across its upper part.
Rendered orange_behind_branch(const Intrinsics& K, double z, const cv::Vec3b& fruit_bgr, const cv::Vec3b& background,
                              double background_z, const cv::Vec3b& bark) {
  RayScene s;
  s.K = K;
  s.background = background;
  s.background_z = background_z;
  const Eigen::Vector3d c = backproject(K, 0.5 * K.width, 0.5 * K.height, z);
  s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, fruit_bgr});
  s.cylinders.push_back({c + Eigen::Vector3d(-0.2, -0.02, -0.06), c + Eigen::Vector3d(0.2, -0.02, -0.06), 0.008, bark});
  return render(s);
}

// An orange of hue 15 (OpenCV units) and saturation about 60, below the
// orange profile's floor of 80, before a pale sky without depth, a branch
// across its upper part (grey bark, below even the relaxed floors).
Rendered pale_orange(const Intrinsics& K, double z) {
  return orange_behind_branch(K, z, cv::Vec3b{115, 132, 150}, cv::Vec3b{235, 225, 215}, 0, cv::Vec3b{70, 72, 75});
}

// A ripe orange before leaves, the whole frame at 8 % of its exposure (about
// -3.6 EV): the orange's value is 10-18, under the orange profile's floor of
// 20.
Rendered dark_orange(const Intrinsics& K, double z) {
  Rendered r = orange_behind_branch(K, z, cv::Vec3b{20, 110, 230}, cv::Vec3b{50, 140, 90}, z + 0.8, cv::Vec3b{62, 78, 96});
  r.frame.bgr.convertTo(r.frame.bgr, CV_8UC3, 0.08);
  return r;
}

// The 74 mm orange of `r` is found by the last search, at a named pixel and
// without one; with that search off (`off`) there is no fruit.
void check_found_by_last_search(const Rendered& r, void (*off)(PipelineConfig&)) {
  const cv::Mat fruit = r.ids == 0;
  const EllipseCompletion ellipse(PipelineConfig{}.ellipse);
  for (const bool named : {true, false}) {
    PipelineConfig cfg;
    if (named) cfg.target_px = Eigen::Vector2d(319.5, 250);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(res.fruit->type == FruitType::Orange);
    CHECK(iou(res.fruit->mask_visible, fruit) >= 0.8);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.15);
    off(cfg);
    CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  }
}

}  // namespace

TEST_CASE("a pale fruit is found with relaxed saturation floors, at a named pixel and without one; no_fruit with the "
          "profiles' floors",
          "[fruit][target]") {
  check_found_by_last_search(pale_orange(d435(), 0.9),
                             [](PipelineConfig& c) { c.fruit.pale_sat_floor_scale = 1.0; });
}

TEST_CASE("without a named pixel, the pale search runs only when the search finds no fruit", "[fruit][target]") {
  // The same pale orange with a ripe one beside it: the ripe one is the
  // only candidate, whatever the scale.
  const Intrinsics K = d435();
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{235, 225, 215};
  s.ellipsoids.push_back({backproject(K, 320, 240, 0.9), {0.037, 0.037, 0.037}, cv::Vec3b{115, 132, 150}});
  s.ellipsoids.push_back({backproject(K, 470, 240, 0.9), {0.037, 0.037, 0.037}, cv::Vec3b{20, 110, 230}});
  const Rendered r = render(s);
  PipelineConfig cfg;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  INFO("status " << to_string(res.status));
  REQUIRE(res.fruit);
  CHECK(iou(res.fruit->mask_visible, r.ids == 1) >= 0.8);
}

TEST_CASE("a fruit in an underexposed frame is found with the value floors scaled, at a named pixel and without one; "
          "no_fruit with the profiles' floors",
          "[fruit][target]") {
  const Rendered r = dark_orange(d435(), 0.9);
  cv::Mat hsv, v;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  cv::extractChannel(hsv, v, 2);
  double v_max = 0;
  cv::minMaxLoc(v, nullptr, &v_max, nullptr, nullptr, r.ids == 0);
  REQUIRE(v_max < PipelineConfig{}.fruit.orange.val_min);
  check_found_by_last_search(r, [](PipelineConfig& c) { c.fruit.dark_search = false; });
}

TEST_CASE("the same orange exposed normally is found without the dark search", "[fruit][target]") {
  const Intrinsics K = d435();
  Rendered r = dark_orange(K, 0.9);
  r.frame.bgr.convertTo(r.frame.bgr, CV_8UC3, 1 / 0.08);
  PipelineConfig cfg;
  cfg.fruit.dark_search = false;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(res.fruit);
  CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.8);
}
