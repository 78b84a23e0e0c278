// The RANSAC line baseline (src/pcl_lines): cutting an inlier set at its
// gaps by hand, and analytic cylinders in front of a far background come
// back as 3D segments near their axes.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "pcl_lines/ransac_lines.hpp"
#include "pipeline/branch_segmentation.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

TEST_CASE("inliers along a line are cut at gaps wider than max_gap", "[ransac]") {
  // 0, 0.01 .. 0.05 | gap 0.05 | 0.10 .. 0.13 | gap 0.07 | 0.20 (alone)
  const std::vector<double> t{0.03, 0.0, 0.01, 0.02, 0.04, 0.05, 0.10, 0.11, 0.12, 0.13, 0.20};
  const auto pieces = cut_at_gaps(t, 0.02, 2);
  REQUIRE(pieces.size() == 2);
  CHECK(pieces[0].t_lo == Approx(0.0));
  CHECK(pieces[0].t_hi == Approx(0.05));
  CHECK(pieces[0].points == 6);
  CHECK(pieces[1].t_lo == Approx(0.10));
  CHECK(pieces[1].t_hi == Approx(0.13));
  CHECK(pieces[1].points == 4);
  CHECK(cut_at_gaps({}, 0.02, 1).empty());
  CHECK(cut_at_gaps({0.2}, 0.02, 1).size() == 1);
}

TEST_CASE("RANSAC lines find two rendered cylinders within 2 cm and 5 degrees, with and without a point cap", "[ransac]") {
  RayScene s;
  const cv::Vec3b bark{62, 78, 96};
  s.cylinders.push_back({{-0.20, 0.06, 0.58}, {0.18, -0.08, 0.66}, 0.010, bark});
  s.cylinders.push_back({{0.05, -0.22, 0.75}, {0.09, 0.20, 0.70}, 0.012, bark});
  const Rendered r = render(s);
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const BranchSegmentationConfig bcfg;
  const cv::Mat branch = segment_branches(hsv, r.frame.depth_m, cv::Mat(), 3.0, bcfg);
  // Without a point cap, with the default one, and capped to 200 voxels (a
  // quarter of the two branches' voxels): the lines stay.
  for (int max_points : {0, RansacLinesConfig{}.max_points, 200}) {
    INFO("max_points " << max_points);
    RansacLinesConfig rcfg;
    rcfg.max_points = max_points;
    const RansacLines est{rcfg};
    CHECK(est.name() == "ransac");
    const auto found = est.detect({}, branch, r.frame.depth_m, r.frame.K);
    REQUIRE(found.size() >= 2);
    for (const auto& c : s.cylinders) {
      double best = 1e9, angle = 90;
      for (const auto& f : found) {
        // End points to the axis line (the front surface is up to a radius
        // in front of it: RANSAC has no offset to the axis).
        const double d = max_endpoint_distance(f, c.a, c.b);
        if (d < best) best = d, angle = line_angle(f.p1_m - f.p0_m, c.b - c.a) * 180.0 / M_PI;
      }
      CHECK(best < 0.02);
      CHECK(angle < 5.0);
    }
  }
  const RansacLines est{RansacLinesConfig{}};
  CHECK(est.detect({}, cv::Mat(), r.frame.depth_m, r.frame.K).empty());
}
