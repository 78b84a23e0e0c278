// Sec. IV-A for green fruit: spheres found by their normals' votes
// (voted_sphere_seeds, fruit_shape.hpp) are fruit-sized spheres only: a
// flat leaf, a foliage mass and a branch of the fruit's hue give none, and
// no candidate. See docs/method.md, "Green fruit behind leaves".
#include <random>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_shape.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kLeafHueGreen{60, 170, 110};  // OpenCV hue ~46: a leaf's and a green apple's

// The search image of segment_fruit_candidates on a 615 px camera (every
// second pixel) and its camera.
struct Search {
  cv::Mat mask, depth;
  Intrinsics K;
};
Search at_half(const Rendered& rd) {
  Search s;
  cv::resize(rd.ids >= 0, s.mask, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
  cv::resize(rd.frame.depth_m, s.depth, cv::Size(), 0.5, 0.5, cv::INTER_NEAREST);
  s.K = rd.frame.K;
  s.K.width /= 2, s.K.height /= 2, s.K.fx /= 2, s.K.fy /= 2, s.K.cx /= 2, s.K.cy /= 2;
  return s;
}

// A flat leaf facing the camera, a foliage mass ten times a fruit's radius
// and a branch of 1 cm radius across the image (the test caster's tubes
// are open), all of a green apple's hue.
RayScene no_fruit_scene() {
  RayScene s;
  s.K = centred_camera(640, 480, 615);
  s.background_z = 2.4;
  s.ellipsoids.push_back({backproject(s.K, 160, 240, 0.8), {0.04, 0.04, 0.0015}, kLeafHueGreen});
  s.ellipsoids.push_back({backproject(s.K, 420, 180, 1.6), {0.35, 0.3, 0.3}, kLeafHueGreen});
  s.cylinders.push_back({backproject(s.K, -40, 420, 0.9), backproject(s.K, 680, 400, 0.9), 0.01, kLeafHueGreen});
  return s;
}

}  // namespace

TEST_CASE("a fruit-sized sphere is the one voted seed among a flat leaf, a foliage mass and a branch",
          "[fruit][colour][green][votes]") {
  const FruitProfile& apple = PipelineConfig().fruit.apple_green;
  const FruitShapeConfig cfg;
  RayScene s = no_fruit_scene();
  std::mt19937 rng(7);
  // Without depth noise, none of them is a sphere.
  const Search clean = at_half(render(s));
  CHECK(voted_sphere_seeds(clean.mask, clean.depth, clean.K, apple, cfg).empty());
  // Apples of the profile's smallest, typical and largest size beside them, under stereo-like noise.
  for (const double radius : {0.5 * apple.min_diameter_m, 0.5 * apple.diameter_m, 0.5 * apple.max_diameter_m}) {
    RayScene with = no_fruit_scene();
    with.ellipsoids.push_back({backproject(with.K, 300, 330, 0.8), {radius, radius, radius}, kLeafHueGreen});
    Rendered rd = render(with);
    add_depth_noise(rd.frame.depth_m, rng, 0.0026);  // sigma 0.0026 z^2, a D435's
    const Search se = at_half(rd);
    const std::vector<SphereSeed> seeds = voted_sphere_seeds(se.mask, se.depth, se.K, apple, cfg);
    INFO("apple radius " << radius << " m: " << seeds.size() << " seeds");
    REQUIRE(!seeds.empty());
    CHECK(rd.ids.at<int>(seeds[0].px * 2) == 2);  // the most votes: the apple
    // at its front's depth (the seed assumes the profile's radius)
    CHECK(std::abs(seeds[0].z_m - (0.8 - radius)) < 0.5 * radius);
  }
}

TEST_CASE("the votes add no fruit candidate on a flat leaf, a foliage mass and a branch under depth noise",
          "[fruit][colour][green][votes]") {
  std::mt19937 rng(11);
  Rendered rd = render(no_fruit_scene());
  add_depth_noise(rd.frame.depth_m, rng, 0.0026);
  cv::Mat hsv;
  cv::cvtColor(rd.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  PipelineConfig cfg;
  auto on_objects = [&] {
    int n = 0;
    for (const FruitBlob& b : segment_fruit_candidates(hsv, rd.frame.depth_m, rd.frame.K, cfg.fruit, std::nullopt, 64))
      n += cv::countNonZero(b.mask & (rd.ids >= 0)) > 0.5 * b.area_px;
    return n;
  };
  const int with_votes = on_objects();
  cfg.fruit.shape.vote_seeds = false;
  CHECK(with_votes == on_objects());
}
