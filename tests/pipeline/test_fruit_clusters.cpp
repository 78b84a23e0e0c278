// Sec. IV-A with touching fruit (src/pipeline/fruit_split.hpp): ray-cast
// clusters of 2-5 touching apples give one candidate per fruit, and the
// target requested at each fruit's projected centre comes back with its
// diameter (size_m, across the view) within 10% for at least 90% of them,
// on a 640x480 D435-like and a 1920x1080 Azure-Kinect-like camera.
#include <algorithm>
#include <cmath>
#include <random>


#include <opencv2/imgproc.hpp>

#include <catch2/catch.hpp>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_split.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

Intrinsics azure_kinect() {
  Intrinsics K;
  K.width = 1920, K.height = 1080, K.fx = K.fy = 917.0, K.cx = 959.5, K.cy = 539.5;
  return K;
}

// n touching apples: each new one touches a random earlier one, mostly
// sideways (a small depth offset), and overlaps none of the others.
RayScene cluster(const Intrinsics& K, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> radius(0.030, 0.042), angle(0, 2 * M_PI), dz(-0.25, 0.25),
      depth(0.45, 1.1), shade(0.85, 1.15);
  RayScene s;
  s.K = K;
  s.background_z = 1.8;
  const double z0 = depth(rng);
  for (int tries = 0; static_cast<int>(s.ellipsoids.size()) < n && tries < 500; ++tries) {
    const double r = radius(rng);
    Eigen::Vector3d c(0.0, 0.0, z0);
    if (!s.ellipsoids.empty()) {
      const auto& base = s.ellipsoids[std::uniform_int_distribution<size_t>(0, s.ellipsoids.size() - 1)(rng)];
      const double a = angle(rng);
      const Eigen::Vector3d dir = Eigen::Vector3d(std::cos(a), std::sin(a), dz(rng)).normalized();
      c = base.c + dir * (base.radii.x() + r);
    }
    bool overlaps = false;
    for (const auto& e : s.ellipsoids) overlaps |= (e.c - c).norm() < e.radii.x() + r - 1e-4;
    if (overlaps) continue;
    const double k = shade(rng);
    const cv::Vec3b red(cv::saturate_cast<uchar>(40 * k), cv::saturate_cast<uchar>(35 * k), cv::saturate_cast<uchar>(190 * k));
    s.ellipsoids.push_back({c, {r, r, r}, red});
  }
  return s;
}

struct ClusterTally {
  int fruits = 0, one_candidate = 0, size_ok = 0;
};

// Fruit i counts as found once when exactly one candidate covers most of its
// visible pixels and that candidate covers little of any other fruit.
void score_cluster(const RayScene& s, const Rendered& r, ClusterTally& t) {
  PipelineConfig cfg;
  cv::Mat hsv;
  cv::cvtColor(r.frame.bgr, hsv, cv::COLOR_BGR2HSV);
  const auto cands = segment_fruit_candidates(hsv, r.frame.depth_m, r.frame.K, cfg.fruit, FruitType::Apple, 64);
  const EllipseCompletion ellipse(cfg.ellipse);
  for (size_t i = 0; i < s.ellipsoids.size(); ++i) {
    const cv::Mat vis = r.ids == static_cast<int>(i);
    const double area = cv::countNonZero(vis);
    ++t.fruits;
    int covering = 0;
    for (const auto& c : cands) {
      const double inter = cv::countNonZero(vis & c.mask);
      if (inter > 0.5 * area && inter > 0.8 * cv::countNonZero(c.mask)) ++covering;
    }
    if (covering == 1) ++t.one_candidate;
    PipelineConfig req = cfg;
    req.target_px = project_px(s.K, s.ellipsoids[i].c);
    const PipelineResult res = run_pipeline(r.frame, req, ellipse);
    const double d_true = 2 * s.ellipsoids[i].radii.x();
    if (res.fruit && std::abs(res.fruit->size_m.maxCoeff() - d_true) <= 0.10 * d_true) ++t.size_ok;
  }
}

}  // namespace

TEST_CASE("clusters of 2-5 touching apples: one candidate per fruit, sizes within 10% for >= 90%", "[fruit][cluster]") {
  for (const Intrinsics& K : {d435(), azure_kinect()}) {
    std::mt19937 rng(K.width == 640 ? 7 : 11);
    ClusterTally t;
    const int clusters = K.width == 640 ? 16 : 6;
    for (int k = 0; k < clusters; ++k) {
      const RayScene s = cluster(K, 2 + k % 4, rng);
      score_cluster(s, render(s), t);
    }
    INFO("camera " << K.width << "x" << K.height << ": " << t.fruits << " fruits, " << t.one_candidate
                   << " with one candidate, " << t.size_ok << " sized within 10%");
    CHECK(t.one_candidate >= 0.9 * t.fruits);
    CHECK(t.size_ok >= 0.9 * t.fruits);
  }
}

TEST_CASE("window maxima: the same pixels as the test against a dilation, for every window size", "[split][property]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 10.f);
  for (const int win : {3, 5, 11, 35}) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(win, win));
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(9, 4), cv::Size(102, 76)}) {
      // Smooth maps (blurred noise, with ridges and plateaus) and rounded
      // ones (ties everywhere), as a distance transform gives.
      cv::Mat map(size, CV_32FC1);
      for (int r = 0; r < map.rows; ++r)
        for (int c = 0; c < map.cols; ++c) map.at<float>(r, c) = u(rng);
      cv::Mat smooth, rounded;
      cv::GaussianBlur(map, smooth, cv::Size(7, 7), 2.0);
      smooth.convertTo(rounded, CV_8U);
      rounded.convertTo(rounded, CV_32F);
      for (const cv::Mat& m : {map, smooth, rounded}) {
        cv::Mat dil;
        cv::dilate(m, dil, kernel);
        const cv::Mat expected = (m >= dil) & (m >= 4.f);
        REQUIRE(cv::countNonZero(window_maxima(m, kernel, 4.f) != expected) == 0);
      }
    }
  }
}
