// Target choice (docs/method.md, "Target choice"): the camera is aimed at
// the fruit of interest, so without a requested pixel the central window is
// searched again with its own histograms (target.centre_window_share), and
// a fruit-sized sphere in the depth at the centre joins the candidates
// (target.centre_sphere). A
// frame-wide hue histogram dominated by other fruit derives a band that
// misses the aimed-at fruit's own red; the window's histogram does not.
#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

TEST_CASE("the aimed-at fruit of a hue the frame's other fruit outnumber is found in the central window", "[fruit][target]") {
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(1280, 720)}) {
    RayScene s;
    s.K = centred_camera(size.width, size.height, 0.95 * size.width);
    s.background_z = 2.5;
    const cv::Vec3b deep_red{60, 20, 190};   // OpenCV hue ~175
    const cv::Vec3b orange_red{20, 75, 200};  // hue ~8: the same cultivar in other light
    s.ellipsoids.push_back({backproject(s.K, 0.5 * size.width, 0.5 * size.height, 1.0), {0.036, 0.036, 0.036}, orange_red});
    // Six larger apples of the other red near the image's edges, nearer.
    for (const auto& [u, v] : std::vector<std::pair<double, double>>{
             {0.1, 0.15}, {0.9, 0.15}, {0.1, 0.85}, {0.9, 0.85}, {0.08, 0.5}, {0.92, 0.5}})
      s.ellipsoids.push_back({backproject(s.K, u * size.width, v * size.height, 0.8), {0.045, 0.045, 0.045}, deep_red});
    const Rendered rd = render(s);
    PipelineConfig cfg;
    const EllipseCompletion ellipse(cfg.ellipse);
    INFO("camera " << size.width << "x" << size.height);
    auto target_id = [&](const PipelineConfig& c) {
      return chosen_object(run_pipeline(rd.frame, c, ellipse), rd.ids, {0, 1, 2, 3, 4, 5, 6});
    };
    CHECK(target_id(cfg) == 0);
    // The frame-wide search alone takes one of the edge apples (or none).
    cfg.target.centre_window_share = 0;
    cfg.target.centre_sphere = false;
    CHECK(target_id(cfg) != 0);
    // The depth sphere at the image centre finds it without the window.
    cfg.target.centre_sphere = true;
    CHECK(target_id(cfg) == 0);
  }
}
