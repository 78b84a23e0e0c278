// The depth sphere at the image centre (target.centre_sphere; docs/method.md,
// "Target choice"): no caller has said a fruit is there, so the sphere must
// fit the readings clearly better than a plane, its rms at most
// target.centre_sphere_max_rms_vs_plane (0.5) of the plane's. A
// leaf-coloured dome 10 cm across and 1.2 cm deep at the centre (a clump of
// leaves), read with stereo noise, passed the named pixel's 0.7 and was
// chosen over a red apple off the centre.
#include <catch2/catch.hpp>

#include <random>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

TEST_CASE("a leaf dome at the image centre does not pass as the centre's fruit over a red apple beside it", "[fruit][target]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const double z = 0.9;
  RayScene s;
  s.K = K;
  s.background_z = 2.0;
  s.ellipsoids.push_back({backproject(K, 150, 240, z), {0.037, 0.037, 0.037}, cv::Vec3b{40, 30, 185}});
  s.ellipsoids.push_back({backproject(K, 320, 240, z), {0.05, 0.05, 0.012}, cv::Vec3b{40, 130, 60}});
  const EllipseCompletion ellipse(PipelineConfig{}.ellipse);
  int apple_now = 0, leaf_before = 0;
  const int draws = 12;
  for (unsigned seed = 1; seed <= draws; ++seed) {
    Rendered rd = render(s);
    std::mt19937 rng(seed);
    add_depth_noise(rd.frame.depth_m, rng, 0.004);  // sigma 3.2 mm at 0.9 m
    PipelineConfig cfg;
    apple_now += chosen_object(run_pipeline(rd.frame, cfg, ellipse), rd.ids, {0, 1}) == 0;
    cfg.target.centre_sphere_max_rms_vs_plane = 0.7;  // the named pixel's (the former rule)
    leaf_before += chosen_object(run_pipeline(rd.frame, cfg, ellipse), rd.ids, {0, 1}) == 1;
  }
  INFO("apple chosen in " << apple_now << " of " << draws << " noise draws; the dome, with 0.7, in " << leaf_before);
  // Noise decides a few draws either way: the rule moves most of them.
  CHECK(apple_now >= 0.75 * draws);
  CHECK(leaf_before >= 0.5 * draws);
}
