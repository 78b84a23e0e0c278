// A ripe fruit without any depth reading (nearer than a time-of-flight
// camera's 0.5 m, outside its depth field of view): when the search with
// depth finds nothing, the fruit is taken at the depth its size gives
// (fruit.depthless_fallback, docs/method.md "Fruit without depth").
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

Rendered without_depth(const cv::Vec3b& colour, const Intrinsics& K, double z) {
  RayScene s;
  s.K = K;
  s.background_z = 1.5;
  s.ellipsoids.push_back({backproject(K, 0.5 * K.width, 0.5 * K.height, z), {0.037, 0.037, 0.037}, colour});
  Rendered r = render(s);
  r.frame.depth_m.setTo(0);  // the whole frame nearer than the sensor's range
  return r;
}

}  // namespace

TEST_CASE("a red apple without depth is found at the depth its size gives; off, or green, it is not", "[fruit][depth]") {
  const Intrinsics K = centred_camera(240, 240, 917);
  const Rendered r = without_depth(cv::Vec3b{40, 30, 185}, K, 0.45);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  for (const bool named : {false, true}) {
    PipelineConfig c = cfg;
    if (named) c.target_px = Eigen::Vector2d(120, 118);
    const PipelineResult res = run_pipeline(r.frame, c, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.9);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.10);
    CHECK(std::abs(res.fruit->center_m.z() - 0.45) <= 0.05);
  }
  // A few readings on it (the background through gaps, 8 % of its pixels)
  // are not the fruit's depth: it is still at the depth its size gives.
  Rendered speckled = r;
  cv::RNG rng(7);
  for (int v = 0; v < speckled.frame.depth_m.rows; ++v)
    for (int u = 0; u < speckled.frame.depth_m.cols; ++u)
      if (rng.uniform(0.0, 1.0) < 0.08) speckled.frame.depth_m.at<float>(v, u) = 2.4f;
  for (const bool named : {false, true}) {
    PipelineConfig c = cfg;
    if (named) c.target_px = Eigen::Vector2d(120, 118);
    const PipelineResult res = run_pipeline(speckled.frame, c, ellipse);
    INFO((named ? "speckled, named pixel" : "speckled, auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.9);
    CHECK(std::abs(res.fruit->center_m.z() - 0.45) <= 0.05);
  }
  cfg.fruit.depthless_fallback = false;
  CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
  // A green apple against foliage of its own hue, without depth: nothing
  // tells the fruit from the leaves, so no fruit is taken there.
  PipelineConfig green;
  const Rendered g = without_depth(cv::Vec3b{40, 150, 90}, K, 0.45);
  const PipelineResult res = run_pipeline(g.frame, green, ellipse);
  CHECK((res.status == Status::NoFruit || cv::countNonZero(res.fruit->mask_visible & (g.ids == 0)) == 0));
}

TEST_CASE("a fruit without depth far off the optical axis is sized by the angle it spans", "[fruit][depth]") {
  // A 240x240 crop at the left edge of a 1920x1080 camera (fx 917): its
  // centre lies 40 degrees off the axis, where a time-of-flight camera's
  // narrower depth field of view gives no reading.
  Intrinsics K = centred_camera(240, 240, 917);
  K.cx = 120 + 0.839 * 917, K.cy = 119.5;
  const Eigen::Vector3d ray = pixel_ray(K, 119.5, 119.5);
  REQUIRE(std::acos(1 / ray.norm()) > 0.69);  // about 40 degrees
  const double distance = 1.2;
  const Eigen::Vector3d p_cam = ray.normalized() * distance;
  RayScene s;
  s.K = K;
  s.background_z = 3.0;
  s.ellipsoids.push_back({p_cam, {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}});
  Rendered r = render(s);
  r.frame.depth_m.setTo(0);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  cfg.target_px = Eigen::Vector2d(120, 120);
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  INFO("status " << to_string(res.status));
  REQUIRE(res.fruit);
  CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.10);
  CHECK(std::abs(res.fruit->center_m.norm() - distance) / distance <= 0.07);
  // Its pixel side over fx, as on the axis, places it too near and sizes it
  // cos(40) = 0.77 of its diameter.
  cfg.fruit.depthless_angular_size = false;
  const PipelineResult on_axis = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(on_axis.fruit);
  CHECK(on_axis.fruit->size_m.maxCoeff() < 0.85 * 0.074);
}

namespace {

// Green shapes without any depth reading in front of a dark background
// (which is in no fruit window).
Rendered green_without_depth(const std::vector<Ellipsoid>& shapes, const Intrinsics& K) {
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{25, 30, 30};
  s.ellipsoids = shapes;
  Rendered r = render(s);
  r.frame.depth_m.setTo(0);
  return r;
}

}  // namespace

TEST_CASE("a green apple without depth is found by its round outline; a leaf or a leaf clump is not", "[fruit][depth]") {
  const Intrinsics K = centred_camera(240, 240, 917);
  const cv::Vec3b green{40, 150, 90};
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  const Rendered apple = green_without_depth({{backproject(K, 120, 120, 0.45), {0.037, 0.037, 0.037}, green}}, K);
  for (const bool named : {false, true}) {
    PipelineConfig c = cfg;
    if (named) c.target_px = Eigen::Vector2d(120, 120);
    const PipelineResult res = run_pipeline(apple.frame, c, ellipse);
    INFO((named ? "named pixel" : "auto") << ": status " << to_string(res.status));
    REQUIRE(res.fruit);
    CHECK(iou(res.fruit->mask_visible, apple.ids == 0) >= 0.85);
    CHECK(std::abs(res.fruit->size_m.maxCoeff() - 0.074) / 0.074 <= 0.15);
    CHECK(std::abs(res.fruit->center_m.z() - 0.45) <= 0.07);
  }
  // Touching a second green apple (both outside the depth's field of view,
  // 38 px in radius), it is still one fruit of its own size.
  const Rendered pair = green_without_depth({{backproject(K, 82, 120, 0.9), {0.037, 0.037, 0.037}, green},
                                             {backproject(K, 158, 120, 0.9), {0.037, 0.037, 0.037}, green}}, K);
  PipelineConfig named = cfg;
  named.target_px = Eigen::Vector2d(82, 120);
  const PipelineResult p = run_pipeline(pair.frame, named, ellipse);
  INFO("pair: status " << to_string(p.status));
  REQUIRE(p.fruit);
  CHECK(iou(p.fruit->mask_visible, pair.ids == 0) >= 0.75);
  CHECK(cv::countNonZero(p.fruit->mask_visible & (pair.ids == 1)) <= 0.1 * cv::countNonZero(pair.ids == 1));
  // Off, the green window stays out of the search without depth.
  PipelineConfig off = cfg;
  off.fruit.depthless_green = false;
  CHECK(run_pipeline(apple.frame, off, ellipse).status == Status::NoFruit);
  // A leaf (three times as long as wide) and a clump of leaves crossing at
  // the centre are no fruit.
  const Rendered leaf = green_without_depth({{backproject(K, 120, 120, 0.45), {0.05, 0.016, 0.003}, green}}, K);
  const Rendered clump = green_without_depth({{backproject(K, 120, 120, 0.45), {0.06, 0.016, 0.003}, green},
                                              {backproject(K, 120, 120, 0.45), {0.016, 0.06, 0.003}, green},
                                              {backproject(K, 150, 150, 0.46), {0.045, 0.014, 0.003}, green}}, K);
  for (const Rendered* r : {&leaf, &clump})
    for (const PipelineConfig* c : {&cfg, &named}) {
      const PipelineResult res = run_pipeline(r->frame, *c, ellipse);
      INFO((r == &leaf ? "leaf" : "clump") << (c == &cfg ? ", auto" : ", named pixel") << ": status " << to_string(res.status));
      CHECK(res.status == Status::NoFruit);
    }
}

TEST_CASE("without a named pixel, a depthless fruit at the centre is chosen over fruit found far behind it", "[fruit][depth][target]") {
  // A crop around an apple too near for the sensor (no reading on it), with
  // two apples at 1.6 m that the search with depth finds.
  const Intrinsics K = centred_camera(240, 240, 917);
  RayScene s;
  s.K = K;
  s.background_z = 2.5;
  s.ellipsoids.push_back({backproject(K, 120, 120, 0.42), {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}});
  s.ellipsoids.push_back({backproject(K, 215, 30, 1.6), {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}});
  s.ellipsoids.push_back({backproject(K, 25, 215, 1.6), {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}});
  Rendered r = render(s);
  r.frame.depth_m.setTo(0, r.ids == 0);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  INFO("status " << to_string(res.status));
  REQUIRE(res.fruit);
  CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.9);
  CHECK(std::abs(res.fruit->center_m.z() - 0.42) <= 0.05);
  // Off, the fruit found with depth are the only candidates.
  cfg.target.centre_depthless = false;
  const PipelineResult off = run_pipeline(r.frame, cfg, ellipse);
  REQUIRE(off.fruit);
  CHECK(cv::countNonZero(off.fruit->mask_visible & (r.ids == 0)) == 0);
  // A blob at the centre with depth readings is not taken for a depthless one.
  Rendered with_depth = render(s);
  cfg.target.centre_depthless = true;
  const PipelineResult d = run_pipeline(with_depth.frame, cfg, ellipse);
  REQUIRE(d.fruit);
  CHECK(std::abs(d.fruit->center_m.z() - 0.42) <= 0.05);
}

TEST_CASE("a green apple without depth touching a leaf with readings is judged by its own core", "[fruit][depth]") {
  // The apple, nearer than the sensor's range, has no reading; the leaf of
  // its hue touching it on one side has readings on a quarter of the green
  // piece they make together. Judged over the whole piece, that piece had
  // readings enough to be left to the search with depth, which found no
  // sphere there. The apple lies away from the image centre, which the
  // search at the centre (target.centre_depthless) reads on its own.
  const Intrinsics K = centred_camera(480, 480, 917);
  const cv::Vec3b green{40, 150, 90};
  RayScene s;
  s.K = K;
  s.background = cv::Vec3b{25, 30, 30};
  s.ellipsoids.push_back({backproject(K, 150, 240, 0.45), {0.037, 0.037, 0.037}, green});
  s.ellipsoids.push_back({backproject(K, 296, 240, 0.47), {0.036, 0.02, 0.004}, green});
  Rendered r = render(s);
  r.frame.depth_m.setTo(0, r.ids == 0);
  const double leaf_share = double(cv::countNonZero(r.ids == 1)) / cv::countNonZero(r.ids >= 0);
  REQUIRE(leaf_share > 0.2);
  REQUIRE(leaf_share < 0.4);
  PipelineConfig cfg;
  cfg.fruit_type = FruitType::Apple;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult res = run_pipeline(r.frame, cfg, ellipse);
  INFO("status " << to_string(res.status));
  REQUIRE(res.fruit);
  // The disc cut (1.15 inscribed radii) takes a strip of the leaf along with
  // the apple; its completion is then too wide (docs/method.md, "Readings
  // on the core, and ripe blobs beside green fruit"), so only the mask is
  // checked here.
  CHECK(iou(res.fruit->mask_visible, r.ids == 0) >= 0.8);
  CHECK(cv::countNonZero(res.fruit->mask_visible & (r.ids == 1)) <= 0.2 * cv::countNonZero(res.fruit->mask_visible));
  cfg.fruit.depthless_green_core_coverage = false;
  CHECK(run_pipeline(r.frame, cfg, ellipse).status == Status::NoFruit);
}
