// The branch stages at a working resolution (working_resolution.hpp;
// docs/method.md, "Branches at a working resolution"): the camera of a
// resized image maps pixel centres to pixel centres, the resized depth never
// mixes readings nor fills holes, a fruit mask survives the halving, and a
// frame of twice a D435's focal length gives its lines, with the 2D segments
// in its own pixels.
#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/working_resolution.hpp"
#include "support/line_coverage.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// Three bark branches and an orange in front of foliage, seen by K.
RayScene small_tree(const Intrinsics& K) {
  const cv::Vec3b bark{70, 88, 108};
  RayScene s;
  s.K = K;
  s.background_z = 1.3;
  s.cylinders = {{{-0.22, 0.08, 0.60}, {0.20, -0.06, 0.64}, 0.010, bark},
                 {{0.06, -0.24, 0.74}, {0.10, 0.22, 0.70}, 0.013, bark},
                 {{-0.25, -0.15, 0.80}, {-0.05, -0.20, 0.78}, 0.009, bark}};
  s.ellipsoids.push_back({{-0.02, 0.02, 0.66}, {0.038, 0.038, 0.036}, {30, 60, 200}});
  return s;
}

int recalled(const std::vector<Segment3D>& lines, const std::vector<Cylinder>& branches) {
  int n = 0;
  for (const auto& c : branches) n += branch_coverage(lines, c) >= 0.5;
  return n;
}

}  // namespace

TEST_CASE("the working scale brings a long focal length down and leaves a short one", "[working_resolution]") {
  CHECK(working_scale(centred_camera(640, 480, 615), 620) == 1.0);
  CHECK(working_scale(centred_camera(1920, 1080, 917), 620) == Approx(620.0 / 917.0));
  CHECK(working_scale(centred_camera(1920, 1080, 917), 0) == 1.0);  // 0: full resolution
}

TEST_CASE("a resized camera sees every point where the resized image shows it", "[working_resolution][property]") {
  const Intrinsics K = centred_camera(1920, 1080, 917);
  const Intrinsics Ks = intrinsics_at_size(K, cv::Size(1298, 730));
  const double sx = 1298.0 / 1920.0, sy = 730.0 / 1080.0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-0.4, 0.2, 0.9),
                                   Eigen::Vector3d(0.7, -0.3, 1.4)}) {
    const Eigen::Vector2d q = project_px(K, p), qs = project_px(Ks, p);
    CHECK(qs.x() == Approx((q.x() + 0.5) * sx - 0.5).margin(1e-9));
    CHECK(qs.y() == Approx((q.y() + 0.5) * sy - 0.5).margin(1e-9));
  }
  // A segment there and back is itself.
  const Segment2D s{{12.5, 700.0}, {1800.0, 40.25}};
  const Segment2D back = segment_between(segment_between(s, K, Ks), Ks, K);
  CHECK((back.p0_px - s.p0_px).norm() < 1e-9);
  CHECK((back.p1_px - s.p1_px).norm() < 1e-9);
}

TEST_CASE("the resized depth keeps its readings unmixed and its holes open", "[working_resolution]") {
  Frame f;
  f.K = centred_camera(200, 100, 400);
  f.bgr = cv::Mat(100, 200, CV_8UC3, cv::Scalar(40, 80, 60));
  f.depth_m = cv::Mat(100, 200, CV_32FC1, cv::Scalar(1.5f));
  f.depth_m(cv::Rect(0, 0, 100, 100)).setTo(0.7f);  // a near surface beside a far one
  f.depth_m(cv::Rect(150, 20, 30, 30)).setTo(0.f);  // a hole
  const Frame w = frame_at_scale(f, 0.5);
  REQUIRE(w.bgr.size() == cv::Size(100, 50));
  REQUIRE(w.depth_m.size() == cv::Size(100, 50));
  CHECK(w.K.fx == Approx(200));
  int others = 0;
  for (int r = 0; r < w.depth_m.rows; ++r)
    for (int c = 0; c < w.depth_m.cols; ++c) {
      const float z = w.depth_m.at<float>(r, c);
      others += z != 0.f && z != 0.7f && z != 1.5f;
    }
  CHECK(others == 0);                                  // no reading between the two surfaces
  CHECK(w.depth_m.at<float>(17, 82) == 0.f);           // the hole stays a hole
  CHECK(f.depth_m.at<float>(0, 0) == 0.7f);            // the frame itself is not touched
}

TEST_CASE("a fruit mask stays set wherever a fruit pixel lay", "[working_resolution]") {
  cv::Mat m = cv::Mat::zeros(100, 100, CV_8UC1);
  m(cv::Rect(41, 0, 1, 100)).setTo(255);  // one pixel wide
  const cv::Mat s = mask_at_size(m, cv::Size(50, 50));
  CHECK(cv::countNonZero(s.col(20)) == 50);
  CHECK(mask_at_size(cv::Mat(), cv::Size(50, 50)).empty());
}

TEST_CASE("a frame at twice a D435's focal length gives its branches, segments in its own pixels",
          "[working_resolution][lines]") {
  const RayScene scene = small_tree(centred_camera(1280, 960, 1230));
  const Rendered r = render(scene);
  PipelineConfig cfg;
  const EllipseCompletion ellipse(cfg.ellipse);
  const PipelineResult work = run_pipeline(r.frame, cfg, ellipse);
  PipelineConfig full_cfg = cfg;
  full_cfg.branch.work_focal_px = 0;
  const PipelineResult full = run_pipeline(r.frame, full_cfg, ellipse);
  CHECK(recalled(full.lines, scene.cylinders) == 3);
  CHECK(recalled(work.lines, scene.cylinders) == 3);
  // Each 2D segment lies along the projected axis of a branch in the
  // frame's pixels (within its projected radius and a few pixels).
  REQUIRE(!work.lines_2d.empty());
  for (const Segment2D& s : work.lines_2d) {
    double best = 1e9;
    for (const Cylinder& c : scene.cylinders) {
      const Eigen::Vector2d a = project_px(scene.K, c.a), b = project_px(scene.K, c.b), d = (b - a).normalized();
      auto off = [&](const Eigen::Vector2d& p) { return std::abs((p - a).x() * d.y() - (p - a).y() * d.x()); };
      best = std::min(best, std::max(off(s.p0_px), off(s.p1_px)) - c.radius * scene.K.fx / c.a.z());
    }
    CHECK(best < 6.0);
  }
}
