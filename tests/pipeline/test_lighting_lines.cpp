// Branch lines in every light (Sec. V-B with colour constancy, docs/method.md
// "Colour constancy"): the same rendered tree under exposure gains of
// -1.5..+1.5 EV and colour casts of +-20% per channel gives the same lines
// (recall by the coverage rule of docs/format.md within 0.05 of the neutral
// frame), and the white balance (off by default) undoes a cast on a grey image.
#include <catch2/catch.hpp>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_segmentation.hpp"
#include "pipeline/colour_constancy.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/hough3d.hpp"
#include "support/line_coverage.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

// The frame as a camera would see it with `ev` stops more light of the
// colour `cast` (linear factors per B, G, R): sRGB decoded, scaled, clipped,
// encoded again.
cv::Mat relight(const cv::Mat& bgr, double ev, const cv::Vec3d& cast) {
  cv::Mat lut(1, 256, CV_8UC3);
  for (int x = 0; x < 256; ++x)
    for (int ch = 0; ch < 3; ++ch) {
      const double c = x / 255.0;
      const double lin = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
      const double l2 = std::min(1.0, lin * std::pow(2.0, ev) * cast[ch]);
      const double s = l2 <= 0.0031308 ? 12.92 * l2 : 1.055 * std::pow(l2, 1 / 2.4) - 0.055;
      lut.at<cv::Vec3b>(0, x)[ch] = cv::saturate_cast<uchar>(s * 255.0);
    }
  cv::Mat out;
  cv::LUT(bgr, lut, out);
  return out;
}

// A small orchard: four bark branches and a fruit in front of a textured
// foliage wall.
std::vector<Cylinder> tree_branches() {
  const cv::Vec3b bark{70, 88, 108};
  return {{{-0.22, 0.08, 0.60}, {0.20, -0.06, 0.64}, 0.010, bark},
          {{0.06, -0.24, 0.74}, {0.10, 0.22, 0.70}, 0.013, bark},
          {{-0.25, -0.15, 0.80}, {-0.05, -0.20, 0.78}, 0.009, bark},
          {{0.12, 0.10, 0.66}, {0.28, 0.18, 0.68}, 0.008, bark}};
}

Rendered tree() {
  RayScene s;
  s.background_z = 1.3;
  s.cylinders = tree_branches();
  s.ellipsoids.push_back({{-0.02, 0.02, 0.66}, {0.038, 0.038, 0.036}, {30, 60, 200}});
  Rendered r = render(s);
  cv::Mat noise(r.frame.bgr.size(), CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(14));
  cv::add(r.frame.bgr, noise, r.frame.bgr, r.ids < 0);
  return {r.frame, r.ids};
}

// Coverage rule (docs/format.md): recalled at >= 50% of the 1 cm samples
// (support/line_coverage.hpp) or >= 10 cm.
double recall(const std::vector<Segment3D>& lines, const std::vector<Cylinder>& branches) {
  int recalled = 0;
  for (const auto& c : branches) {
    const double covered = branch_coverage(lines, c);
    const double len = (c.b - c.a).norm();
    const int n = static_cast<int>(std::floor(len / 0.01)) + 1;
    if (covered >= 0.5 || std::lround(covered * n) >= 10) ++recalled;
  }
  return double(recalled) / double(branches.size());
}

std::vector<Segment3D> lines_of(const cv::Mat& bgr, const Frame& f, const PipelineConfig& cfg) {
  const cv::Mat branch = segment_branches_bgr(bgr, f.depth_m, cv::Mat(), 1.2, cfg.colour_constancy, cfg.branch);
  return detect_segments_3d(detect_segments_2d(branch, cfg.hough2d), branch, f.depth_m, f.K, cfg.hough3d);
}

}  // namespace

TEST_CASE("shades of gray undoes a colour cast on a grey image and normalises its value", "[colour]") {
  cv::Mat grey(40, 40, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::randu(grey, cv::Scalar::all(60), cv::Scalar::all(140));
  const cv::Mat cast = relight(grey, -1.0, {1.2, 1.0, 0.8});
  ColourConstancyConfig cfg;
  cfg.white_balance = true;  // off in the pipeline's defaults (config.hpp); the function itself is tested
  const cv::Mat a = normalise_colour(grey, cv::Mat(), cfg), b = normalise_colour(cast, cv::Mat(), cfg);
  const cv::Scalar ma = cv::mean(a), mb = cv::mean(b);
  for (int ch = 0; ch < 3; ++ch) CHECK(std::abs(ma[ch] - mb[ch]) < 6.0);
  CHECK(std::abs(mb[0] - mb[2]) < 6.0);  // the cast is gone
  ColourConstancyConfig off = cfg;
  off.enabled = false;
  CHECK(cv::norm(normalise_colour(cast, cv::Mat(), off), cast, cv::NORM_INF) == 0);
}

TEST_CASE("the same tree under -1.5..+1.5 EV and +-20% casts gives the same lines", "[colour][lines]") {
  const Rendered r = tree();
  const std::vector<Cylinder> branches = tree_branches();
  const PipelineConfig cfg;
  const double ref = recall(lines_of(r.frame.bgr, r.frame, cfg), branches);
  CHECK(ref >= 0.75);
  for (double ev : {-1.5, -0.75, 0.75, 1.5})
    for (const cv::Vec3d& cast : {cv::Vec3d(1, 1, 1), cv::Vec3d(1.2, 1.0, 0.8), cv::Vec3d(0.8, 1.0, 1.2),
                                  cv::Vec3d(1.0, 1.2, 1.0), cv::Vec3d(1.0, 0.8, 1.0)}) {
      const cv::Mat lit = relight(r.frame.bgr, ev, cast);
      const double got = recall(lines_of(lit, r.frame, cfg), branches);
      INFO("ev " << ev << " cast " << cast << ": recall " << got << " vs " << ref);
      CHECK(std::abs(got - ref) <= 0.05);
    }
}
