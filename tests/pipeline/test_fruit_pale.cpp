// A fruit that reads paler than every ripe profile's saturation floor
// (against a bright sky, under veiling glare): when the search finds no
// fruit, or none at a named pixel, it runs once more with the floors
// relaxed (fruit.pale_sat_floor_scale, docs/method.md, "Pale fruit").
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// An orange of hue 15 (OpenCV units) and saturation about 60, below the
// orange profile's floor of 80, before a pale sky without depth, a branch
// across its upper part (grey bark, below even the relaxed floors).
Rendered pale_orange(const Intrinsics& K, double z) {
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{235, 225, 215};
  const Eigen::Vector3d c = backproject(K, 0.5 * K.width, 0.5 * K.height, z);
  s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, cv::Vec3b{115, 132, 150}});
  s.cylinders.push_back({c + Eigen::Vector3d(-0.2, -0.02, -0.06), c + Eigen::Vector3d(0.2, -0.02, -0.06), 0.008,
                         cv::Vec3b{70, 72, 75}});
  return render(s);
}

}  // namespace

TEST_CASE("a pale fruit is found with relaxed saturation floors, at a named pixel and without one; no_fruit with the "
          "profiles' floors",
          "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const Rendered r = pale_orange(K, 0.9);
  const cv::Mat fruit = r.ids == 0;
  const EllipseCompletion ellipse(PipelineConfig{}.ellipse);
  for (const bool named : {true, false}) {
    PipelineConfig cfg;
    if (named) cfg.target_px = Eigen::Vector2d(319.5, 250);
    const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(iou(res.fruit->mask_visible, fruit) >= 0.8);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.15);
    // The profiles' own floors: no fruit.
    cfg.fruit.pale_sat_floor_scale = 1.0;
    CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  }
}

TEST_CASE("without a named pixel, the pale search runs only when the search finds no fruit", "[fruit][target]") {
  // The same pale orange with a ripe one beside it: the ripe one is the
  // only candidate, whatever the scale.
  const Intrinsics K = centred_camera(640, 480, 615);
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
