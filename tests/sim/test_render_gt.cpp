// Rendering and ground truth: the VTK camera is the contract's pinhole, the
// ID pass gives exact z, masks nest, visible fractions and occludes_target
// follow their definitions.
#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "sim/ground_truth.hpp"
#include "sim/mesh_builder.hpp"
#include "sim/scene_renderer.hpp"
#include "sim/synth.hpp"

using namespace pushview;
using namespace pushview::sim;

namespace {
SceneModel lone_fruit(const Eigen::Vector3d& c, const Intrinsics& K) {
  SceneModel m;
  m.camera = K;
  Fruit f;
  f.id = 1;
  f.target = true;
  f.center = c;
  f.radii = {0.04, 0.04, 0.04};
  f.stem_top = c;  // no stem
  m.fruits.push_back(f);
  return m;
}
}  // namespace

TEST_CASE("the render's camera is the contract's pinhole (principal point, focal length, z)") {
  Intrinsics K;
  K.cx = 300.5;  // off-centre principal point
  K.cy = 250.5;
  const Eigen::Vector3d c(0.05, -0.03, 0.6);
  const SceneModel m = lone_fruit(c, K);
  SceneRenderer& r = thread_renderer(K.width, K.height);
  const IdRender id = r.ids(m, 0);
  const cv::Mat mask = id.cat == kFruit;
  const cv::Moments mo = cv::moments(mask, true);
  REQUIRE(mo.m00 > 100);
  const Eigen::Vector2d px = project_px(K, c);
  CHECK(mo.m10 / mo.m00 == Approx(px.x()).margin(0.3));
  CHECK(mo.m01 / mo.m00 == Approx(px.y()).margin(0.3));
  // Silhouette radius of a sphere: f * r / sqrt(z^2 - r^2) (about), area pi r_px^2.
  const double r_px = K.fy * 0.04 / std::sqrt(c.squaredNorm() - 0.04 * 0.04);
  CHECK(std::sqrt(mo.m00 / M_PI) == Approx(r_px).epsilon(0.02));
  // z along the optical axis at the pixel facing the front pole.
  const Eigen::Vector3d front = c - 0.04 * c.normalized();
  const Eigen::Vector2d fp = project_px(K, front);
  CHECK(id.z_m.at<float>(int(std::lround(fp.y())), int(std::lround(fp.x()))) == Approx(front.z()).margin(0.0015));
}

TEST_CASE("non-square pixels: fx scales the width, fy the height") {
  Intrinsics K;
  K.fx = 580;
  K.fy = 640;
  const Eigen::Vector3d c(0.0, 0.0, 0.5);
  SceneRenderer& r = thread_renderer(K.width, K.height);
  const cv::Mat mask = r.ids(lone_fruit(c, K), 0).cat == kFruit;
  const cv::Moments mo = cv::moments(mask, true);
  REQUIRE(mo.m00 > 100);
  const double a = 2 * std::sqrt(mo.mu20 / mo.m00), b = 2 * std::sqrt(mo.mu02 / mo.m00);  // ellipse semi-axes
  const double rr = 0.04 / std::sqrt(0.25 - 0.04 * 0.04);
  CHECK(a == Approx(K.fx * rr).epsilon(0.02));
  CHECK(b == Approx(K.fy * rr).epsilon(0.02));
}

TEST_CASE("synthesised scene: ground truth follows the contract's definitions") {
  SynthParams p;
  p.fruit = "orange";
  p.lighting = "sunny";
  p.level = "mid";
  p.seed = 77;
  SynthInfo info;
  const SceneModel m = choose_model(p, &info);
  const Scene s = render_scene(m, "orange_sunny_77");
  CHECK(info.in_band);
  REQUIRE(s.target() != nullptr);
  const SceneFruit& t = *s.target();
  CHECK(t.visible_fraction >= 0.45);
  CHECK(t.visible_fraction <= 0.70);
  CHECK(cv::countNonZero(t.mask_visible & ~t.mask_full) == 0);
  CHECK(t.visible_fraction == Approx(double(cv::countNonZero(t.mask_visible)) / cv::countNonZero(t.mask_full)));
  CHECK(s.bgr.type() == CV_8UC3);
  CHECK(s.depth_raw.type() == CV_16UC1);
  // Depth on the visible target is its surface: between the front pole and the centre (+ noise).
  cv::Mat d;
  s.depth_raw.convertTo(d, CV_64F, s.camera.depth_scale_m);
  const double med = cv::mean(d, t.mask_visible & (s.depth_raw > 0))[0];
  CHECK(med > t.center_m.z() - t.radii_m.maxCoeff() - 0.01);
  CHECK(med < t.center_m.z() + 0.01);
  int occluding = 0;
  for (const auto& b : s.branches) occluding += b.occludes_target;
  CHECK(occluding >= 1);
  // The target's colour is the fruit's: orange pixels (R > G > B) dominate its visible mask.
  const cv::Scalar mean_bgr = cv::mean(s.bgr, t.mask_visible);
  CHECK(mean_bgr[2] > mean_bgr[1]);
  CHECK(mean_bgr[1] > mean_bgr[0]);
}
