// Algorithm 1 on analytic cylinders: 3D segments within 1 cm and 3 degrees,
// and two branches that cross in the image at different depths come back
// as two segments.
#include <catch2/catch.hpp>

#include "pipeline/branch_segmentation.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/hough3d.hpp"
#include "support/raycast.hpp"

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kBark{62, 78, 96};

std::vector<Segment3D> detect(const Rendered& r, const PipelineConfig& cfg = {}) {
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const cv::Mat branch = segment_branches(hsv, r.frame.depth_m, cv::Mat(), 3.0, cfg.branch);
  const auto segs2d = detect_segments_2d(branch, cfg.hough2d);
  return detect_segments_3d(segs2d, branch, r.frame.depth_m, r.frame.K, cfg.hough3d);
}

// Index of the detected segment that matches the cylinder axis best, or -1.
int match(const std::vector<Segment3D>& found, const Cylinder& c, double* dist, double* angle) {
  int best = -1;
  *dist = 1e9;
  for (size_t i = 0; i < found.size(); ++i) {
    const double d = max_endpoint_distance(found[i], c.a, c.b);
    if (d < *dist) *dist = d, best = static_cast<int>(i);
  }
  if (best >= 0) *angle = line_angle(found[best].p1_m - found[best].p0_m, c.b - c.a) * 180.0 / M_PI;
  return best;
}

// Branch points of a strip along x at height y and depth z, as the
// pipeline's branch_points gives them: x from lo to hi by step, skipping
// the open interval of `gap`; across, from -half to +half by step.
struct Range { double lo, hi, step; };
struct Across { double half, step; };
struct Gap { double lo = 1, hi = 0; };  // default: none
BranchPoints strip_along_x(const Intrinsics& K, Range x_range, double y, Across across, double z, Gap gap = {}) {
  BranchPoints pts;
  for (double x = x_range.lo; x <= x_range.hi; x += x_range.step) {
    if (x > gap.lo && x < gap.hi) continue;
    for (double dy = -across.half; dy <= across.half; dy += across.step) {
      const Eigen::Vector3d p_cam(x, y + dy, z);
      const Eigen::Vector2d uv = project_px(K, p_cam);
      pts.uv.emplace_back(float(uv.x()), float(uv.y()));
      pts.p_cam.push_back(p_cam);
    }
  }
  return pts;
}

}  // namespace

TEST_CASE("cylinders rendered into depth come back as 3D segments within 1 cm and 3 degrees", "[hough3d]") {
  RayScene s;
  s.cylinders.push_back({{-0.20, 0.06, 0.58}, {0.18, -0.08, 0.66}, 0.010, kBark});
  s.cylinders.push_back({{0.05, -0.22, 0.75}, {0.09, 0.20, 0.70}, 0.012, kBark});
  const Rendered r = render(s);
  const auto found = detect(r);
  REQUIRE(found.size() >= 2);
  for (const auto& f : found)
    INFO("found " << f.p0_m.transpose() << " -> " << f.p1_m.transpose());
  for (const auto& c : s.cylinders) {
    double dist, angle = 90;
    REQUIRE(match(found, c, &dist, &angle) >= 0);
    CHECK(dist < 0.01);
    CHECK(angle < 3.0);
  }
}

TEST_CASE("two branches crossing in the image at different depths are two 3D segments", "[hough3d]") {
  // Nearly the same image line, 25 cm apart in depth: one 2D segment, two 3D ones.
  RayScene s;
  const Eigen::Vector3d a0(-0.15, 0.00, 0.50), a1(0.15, 0.03, 0.50);
  s.cylinders.push_back({a0, a1, 0.008, kBark});
  const double k = 0.80 / 0.50;  // the far branch on the same rays, but rotated a little
  s.cylinders.push_back({Eigen::Vector3d(-0.15 * k, 0.05 * k, 0.80), Eigen::Vector3d(0.15 * k, -0.02 * k, 0.80),
                         0.012, kBark});
  const Rendered r = render(s);
  const auto found = detect(r);
  int matched = 0;
  for (const auto& c : s.cylinders) {
    double dist, angle = 90;
    if (match(found, c, &dist, &angle) >= 0 && dist < 0.015 && angle < 5.0) ++matched;
  }
  CHECK(matched == 2);
}

TEST_CASE("similar 2D lines are merged, distinct ones kept", "[hough2d]") {
  std::vector<BranchSegment2D> segs;
  segs.push_back({{{100, 100}, {300, 110}}, 4});
  segs.push_back({{{120, 106}, {320, 116}}, 4});  // within rho_th and theta_th of the first
  segs.push_back({{{100, 300}, {300, 100}}, 4});  // another direction
  const auto kept = remove_similar_lines(segs, 25, M_PI / 6);
  REQUIRE(kept.size() == 2);
  // The merged one covers both extents.
  const double len = (kept[0].seg.p1_px - kept[0].seg.p0_px).norm();
  CHECK(len > 215);
}

TEST_CASE("similar 2D lines side by side are one branch only when their strips touch", "[hough2d]") {
  // Two thin branches (3 px radius) 24 px apart and 4 degrees off: within
  // the paper's rho and theta thresholds, but two strips.
  std::vector<BranchSegment2D> segs;
  segs.push_back({{{100, 100}, {400, 100}}, 3});
  segs.push_back({{{150, 124}, {350, 138}}, 3});
  CHECK(remove_similar_lines(segs, 25, M_PI / 6).size() == 1);        // the printed rule merges them
  CHECK(remove_similar_lines(segs, 25, M_PI / 6, 2.0).size() == 2);   // strips apart: both stay
  // One thick strip (8 px radius) seen as two lines 6 px apart: merged.
  std::vector<BranchSegment2D> thick;
  thick.push_back({{{100, 200}, {400, 200}}, 8});
  thick.push_back({{{120, 206}, {380, 206}}, 8});
  CHECK(remove_similar_lines(thick, 25, M_PI / 6, 2.0).size() == 1);
}

namespace {

// Longest share of the segment a..b that one found segment within 3 degrees
// of its direction covers (its end points within 3 px of a..b's line).
double covered_share(const std::vector<BranchSegment2D>& found, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  const double len = (b - a).norm();
  double best = 0;
  for (const auto& s : found) {
    const Eigen::Vector2d e = s.seg.p1_px - s.seg.p0_px;
    if (std::abs(e.normalized().dot(d)) < std::cos(3.0 * M_PI / 180.0)) continue;
    auto off = [&](const Eigen::Vector2d& p) { const Eigen::Vector2d w = p - a; return std::abs(w.x() * d.y() - w.y() * d.x()); };
    if (off(s.seg.p0_px) > 3 || off(s.seg.p1_px) > 3) continue;
    const double t0 = (s.seg.p0_px - a).dot(d), t1 = (s.seg.p1_px - a).dot(d);
    best = std::max(best, (std::min(len, std::max(t0, t1)) - std::max(0.0, std::min(t0, t1))) / len);
  }
  return best;
}

}  // namespace

TEST_CASE("a twig one or two pixels wide at the Hough's half resolution is one 2D segment", "[hough2d]") {
  // A 3 px wide twig (5 mm at 1 m on a D435) at four angles: at half
  // resolution hardly a pixel of it lies a full pixel inside the mask.
  for (const double angle_deg : {0.0, 20.0, 45.0, 80.0}) {
    cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
    const Eigen::Vector2d a(120, 300);
    const Eigen::Vector2d b = a + 260 * Eigen::Vector2d(std::cos(angle_deg * M_PI / 180), -std::sin(angle_deg * M_PI / 180));
    cv::line(mask, cv::Point(int(a.x()), int(a.y())), cv::Point(int(b.x()), int(b.y())), cv::Scalar(255), 2);  // 3 px wide
    Hough2DConfig cfg;
    CHECK(covered_share(detect_segments_2d(mask, cfg), a, b) > 0.8);
    cfg.thin_ridges = false;  // the ridge a full pixel inside: a dotted line or none
    CHECK(covered_share(detect_segments_2d(mask, cfg), a, b) < 0.5);
  }
}

TEST_CASE("the rotation of Algorithm 1 takes the plane normal onto z", "[hough3d]") {
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0)}) {
    const Eigen::Matrix3d R = rotation_normal_to_z(n.normalized());
    CHECK((R * n.normalized() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
    CHECK(std::abs(R.determinant() - 1.0) < 1e-9);
  }
}

TEST_CASE("a branch continuing past a gap is refined on both sides of it", "[hough3d]") {
  // One straight branch at 1 m seen as two pieces (a leaf hides 4 cm of
  // it, twice hough3d.max_gap_m): 20 cm, then 8 cm. The 2D segment spans
  // both; the shorter piece lies on the longer one's line beyond its end.
  const Intrinsics K = centred_camera(640, 480, 615);
  const BranchPoints pts = strip_along_x(K, {-0.15, 0.17, 0.0015}, 0.02, {0.004, 0.002}, 1.0, {0.05, 0.09});
  BranchSegment2D s;
  s.seg.p0_px = project_px(K, {-0.15, 0.02, 1.0});
  s.seg.p1_px = project_px(K, {0.17, 0.02, 1.0});
  s.radius_px = 0;  // no offset to the axis: the points are the axis here
  auto covers = [](const std::vector<Segment3D>& found, double x_lo, double x_hi) {
    for (const auto& f : found) {
      const double lo = std::min(f.p0_m.x(), f.p1_m.x()), hi = std::max(f.p0_m.x(), f.p1_m.x());
      if (lo <= x_lo + 0.01 && hi >= x_hi - 0.01 && std::abs(f.p0_m.z() - 1.0) < 0.01) return true;
    }
    return false;
  };
  Hough3DConfig cfg;
  const auto found = extend_segment_to_3d(s, pts, K, cfg);
  for (const auto& f : found) UNSCOPED_INFO("found " << f.p0_m.transpose() << " -> " << f.p1_m.transpose());
  CHECK(covers(found, -0.15, 0.05));
  CHECK(covers(found, 0.09, 0.17));
  SECTION("hough3d.raster_passes = 1 (one raster Hough, as printed) loses the short piece here") {
    // OpenCV's probabilistic Hough cleared its pixels in a walk too short to be a line.
    cfg.raster_passes = 1;
    CHECK_FALSE(covers(extend_segment_to_3d(s, pts, K, cfg), 0.09, 0.17));
  }
  SECTION("hough3d.seen_within_extent = false skips the continuation, as before") {
    cfg.seen_within_extent = false;
    const auto before = extend_segment_to_3d(s, pts, K, cfg);
    CHECK(covers(before, -0.15, 0.05));
    CHECK_FALSE(covers(before, 0.09, 0.17));
  }
}

TEST_CASE("branch points join a 2D segment's plane a metric margin beyond its ends, on any camera", "[hough3d]") {
  // A branch at 0.4 m whose 2D segment covers only its middle 12 cm (the
  // rest split off into other 2D pieces): the points up to
  // hough3d.extent_margin_m (2 cm) beyond the segment's ends join it.
  for (const Intrinsics& K : {centred_camera(640, 480, 615), centred_camera(1920, 1080, 917)}) {
    const BranchPoints pts = strip_along_x(K, {-0.10, 0.10, 0.001}, 0.0, {0.003, 0.0015}, 0.4);
    BranchSegment2D s;
    s.seg.p0_px = project_px(K, {-0.06, 0.0, 0.4});
    s.seg.p1_px = project_px(K, {0.06, 0.0, 0.4});
    Hough3DConfig cfg;
    auto extent = [&](const Hough3DConfig& c) {
      double lo = 1, hi = -1;
      for (const auto& f : extend_segment_to_3d(s, pts, K, c))
        lo = std::min({lo, f.p0_m.x(), f.p1_m.x()}), hi = std::max({hi, f.p0_m.x(), f.p1_m.x()});
      return std::make_pair(lo, hi);
    };
    CAPTURE(K.width);
    const auto metric = extent(cfg);
    CHECK(metric.first == Approx(-0.08).margin(0.006));
    CHECK(metric.second == Approx(0.08).margin(0.006));
    cfg.extent_margin_m = 0;  // the fixed 10 px: 6.5 mm at 615 px, 4.4 mm at 917 px
    const auto pixels = extent(cfg);
    CHECK(pixels.second - pixels.first < metric.second - metric.first - 0.02);
  }
}

TEST_CASE("a short line counts when it continues a long one across a gap, and only then", "[hough3d]") {
  // A long line along x at 1 m, from -0.15 to 0.05; short pieces of 4 cm
  // (below hough3d.min_length_m, 6 cm) around it. Defaults: parallel within
  // 10 degrees, both ends within 2.5 cm of the long line, the nearer end
  // within 20 cm of its extent.
  const Hough3DConfig cfg;
  const std::vector<Segment3D> long_lines{{{-0.15, 0, 1}, {0.05, 0, 1}, false}};
  auto kept = [&](const Segment3D& s) { return collinear_continuations({s}, long_lines, cfg).size() == 1; };
  CHECK(kept({{0.12, 0, 1}, {0.16, 0, 1}, false}));          // 7 cm beyond the end: a fruit's width hides it
  CHECK(kept({{-0.21, 0.01, 1}, {-0.25, 0.01, 1}, false}));  // before the start, reversed, 1 cm off the line
  CHECK(kept({{0.0, 0.0, 1.0}, {0.04, 0.0, 1.0}, false}));   // overlapping: no gap
  CHECK_FALSE(kept({{0.30, 0, 1}, {0.34, 0, 1}, false}));    // 25 cm beyond: another piece of wood
  CHECK_FALSE(kept({{0.12, 0.04, 1}, {0.16, 0.04, 1}, false}));  // parallel, 4 cm beside it
  const double a = 20 * M_PI / 180;                          // 20 degrees off, from the line's end on
  CHECK_FALSE(kept({{0.06, 0, 1}, {0.06 + 0.04 * std::cos(a), 0.04 * std::sin(a), 1}, false}));
  CHECK_FALSE(kept({{0.12, 0, 1.04}, {0.16, 0, 1.04}, false}));  // on the same rays, 4 cm behind
}

TEST_CASE("a branch piece shorter than the minimum beyond a fruit in front of it is found", "[hough3d]") {
  // A branch at 0.42 m; a green fruit in front hides x in [0.015, 0.085]
  // of it: a 16.5 cm piece, then a 4.5 cm one, each its own 2D segment.
  RayScene s;
  s.background_z = 1.0;
  s.cylinders.push_back({{-0.15, 0.0, 0.42}, {0.13, 0.0, 0.42}, 0.006, kBark});
  s.ellipsoids.push_back({{0.05 * 0.36 / 0.42, 0.0, 0.36}, {0.03, 0.03, 0.03}, {60, 160, 80}});
  const Rendered r = render(s);
  auto covers_short_piece = [](const std::vector<Segment3D>& found) {
    for (const auto& f : found) {
      const double lo = std::min(f.p0_m.x(), f.p1_m.x()), hi = std::max(f.p0_m.x(), f.p1_m.x());
      const double z = 0.5 * (f.p0_m.z() + f.p1_m.z());
      if (lo <= 0.095 && hi >= 0.12 && std::abs(f.p0_m.y()) < 0.01 && std::abs(z - 0.42) < 0.015) return true;
    }
    return false;
  };
  PipelineConfig cfg;
  const auto found = detect(r, cfg);
  for (const auto& f : found) UNSCOPED_INFO("found " << f.p0_m.transpose() << " -> " << f.p1_m.transpose());
  CHECK(covers_short_piece(found));
  cfg.hough3d.short_min_length_m = 0;  // no short line kept: the piece is lost
  CHECK_FALSE(covers_short_piece(detect(r, cfg)));
}
