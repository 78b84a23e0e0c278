// The visible fruit grown on its surface (fruit_surface_grow.hpp,
// docs/method.md "The visible fruit grown on its surface"): the colour
// windows miss a bicolour apple's yellow band; its depth is the apple's, so
// the band joins M. A leaf in front of the apple and a touching neighbour
// do not; nor does anything when the key is off. A branch across the apple
// parts its surface: the piece beyond joins through the branch (step 4 of
// that section), and nothing behind the apple does. The same fruit found
// by two searches does not keep the grown mask from its own pixels. A far
// apple, whose readings scatter by more than 0.12 radii, still grows.
#include <catch2/catch.hpp>

#include <random>
#include <tuple>

#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_surface_grow.hpp"
#include "pipeline/pipeline.hpp"
#include "support/raycast.hpp"

using namespace pushview;
using namespace pushview::test;

namespace {

const cv::Vec3b kRed{40, 30, 185};
const cv::Vec3b kYellow{60, 200, 225};  // a Golden-type streak: hue ~25, outside the red band
const cv::Vec3b kLeaf{40, 120, 50};

// An apple at the image centre with a yellow band across its upper third
// (painted on the rendered colour; the depth is the apple's).
Rendered bicolour_apple(const Intrinsics& K, double z, std::mt19937& rng) {
  RayScene s;
  s.K = K;
  s.background_z = z + 0.8;
  s.ellipsoids.push_back({backproject(K, 0.5 * K.width, 0.5 * K.height, z), {0.037, 0.037, 0.037}, kRed});
  Rendered r = render(s);
  const double r_px = 0.037 * K.fx / z;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u)
      if (r.ids.at<int>(v, u) == 0 && v < 0.5 * K.height - 0.2 * r_px && v > 0.5 * K.height - 0.7 * r_px)
        r.frame.bgr.at<cv::Vec3b>(v, u) = kYellow;
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  return r;
}

// A 74 mm red apple at the image centre, z metres away, 1.5 m before the
// background (ellipsoid 0).
RayScene apple_at_centre(const Intrinsics& K, double z) {
  RayScene s;
  s.K = K;
  s.background_z = 1.5;
  s.ellipsoids.push_back({backproject(K, 0.5 * K.width, 0.5 * K.height, z), {0.037, 0.037, 0.037}, kRed});
  return s;
}

// Its touching neighbour on the right, as large.
void add_touching_neighbour(RayScene& s) {
  s.ellipsoids.push_back({s.ellipsoids[0].c + Eigen::Vector3d(0.074, 0.0, 0.0), {0.037, 0.037, 0.037}, kRed});
}

// An apple candidate of the given mask (its box and area measured) and median depth.
FruitBlob apple_blob(const cv::Mat& mask, double depth_median_m) {
  FruitBlob b;
  b.type = FruitType::Apple;
  b.mask = mask.clone();
  b.bbox = cv::boundingRect(b.mask);
  b.area_px = cv::countNonZero(b.mask);
  b.depth_median_m = depth_median_m;
  return b;
}

double visible_recall(const PipelineResult& res, const Rendered& r, int id) {
  const cv::Mat truth = r.ids == id;
  return double(cv::countNonZero(res.fruit->mask_visible & truth)) / cv::countNonZero(truth);
}

}  // namespace

TEST_CASE("a bicolour apple's yellow band joins its visible mask through the depth; off, it stays out", "[fruit][grow]") {
  std::mt19937 rng(11);
  for (const auto& [K, z] : {std::pair{centred_camera(640, 480, 615), 0.7}, std::pair{centred_camera(240, 240, 917), 1.0}}) {
    const Rendered r = bicolour_apple(K, z, rng);
    PipelineConfig cfg;
    cfg.fruit_type = FruitType::Apple;
    const EllipseCompletion ellipse(cfg.ellipse);
    const PipelineResult on = run_pipeline(r.frame, cfg, ellipse);
    cfg.fruit.surface_grow.enabled = false;
    const PipelineResult off = run_pipeline(r.frame, cfg, ellipse);
    REQUIRE(on.fruit);
    REQUIRE(off.fruit);
    INFO("camera " << K.width << "x" << K.height << ": recall on " << visible_recall(on, r, 0) << ", off "
                   << visible_recall(off, r, 0));
    CHECK(visible_recall(off, r, 0) < 0.85);  // the band is not red
    CHECK(visible_recall(on, r, 0) >= 0.95);
    // Nothing beyond the apple joins.
    CHECK(cv::countNonZero(on.fruit->mask_visible & (r.ids != 0)) <= 0.02 * cv::countNonZero(r.ids == 0));
  }
}

TEST_CASE("a leaf in front of the apple and a touching neighbour do not join its mask", "[fruit][grow]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const double z = 0.7;
  RayScene s = apple_at_centre(K, z);
  const Eigen::Vector3d c = s.ellipsoids[0].c;
  s.ellipsoids.push_back({c + Eigen::Vector3d(0.0, 0.03, -0.045), {0.03, 0.02, 0.003}, kLeaf});  // 1 cm in front of the surface
  add_touching_neighbour(s);
  const Rendered r = render(s);
  PipelineConfig cfg;
  FruitBlob blob;
  blob.type = FruitType::Apple;
  blob.mask = (r.ids == 0);
  blob.bbox = cv::boundingRect(blob.mask);
  blob.area_px = cv::countNonZero(blob.mask);
  blob.depth_median_m = z - 0.03;
  // Only the upper half was segmented: the rest grows back, the leaf and the neighbour do not.
  blob.mask(cv::Rect(0, 240, 640, 240)).setTo(0);
  blob.bbox = cv::boundingRect(blob.mask);
  blob.area_px = cv::countNonZero(blob.mask);
  FruitBlob neighbour;
  neighbour.type = FruitType::Apple;
  neighbour.mask = (r.ids == 2);
  neighbour.bbox = cv::boundingRect(neighbour.mask);
  const FruitBlob grown = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {neighbour}, cfg.fruit.surface_grow);
  const int apple = cv::countNonZero(r.ids == 0);
  CHECK(cv::countNonZero(grown.mask & (r.ids == 0)) >= 0.95 * apple);
  CHECK(cv::countNonZero(grown.mask & (r.ids == 1)) == 0);
  CHECK(cv::countNonZero(grown.mask & (r.ids == 2)) == 0);
  CHECK(grown.area_px == cv::countNonZero(grown.mask));
}

TEST_CASE("the same fruit found twice does not keep its own pixels out; a touching neighbour stays out", "[fruit][grow]") {
  const Intrinsics K = centred_camera(640, 480, 615);
  const double z = 0.7;
  RayScene s = apple_at_centre(K, z);
  add_touching_neighbour(s);
  const Rendered r = render(s);
  // The depth sphere's mask at a named pixel: the apple's central disc. The
  // colour blob of the same apple: its upper two thirds, over the disc.
  cv::Mat disc = cv::Mat::zeros(r.ids.size(), CV_8UC1);
  const double r_px = 0.037 * K.fx / z;
  cv::circle(disc, cv::Point(320, 240), static_cast<int>(0.45 * r_px), cv::Scalar(255), cv::FILLED);
  const FruitBlob sphere = apple_blob(disc & (r.ids == 0), z - 0.035);
  cv::Mat upper = r.ids == 0;
  upper(cv::Rect(0, static_cast<int>(240 + 0.5 * r_px), 640, 480 - static_cast<int>(240 + 0.5 * r_px))).setTo(0);
  const std::vector<FruitBlob> others{apple_blob(upper, z - 0.03), apple_blob(r.ids == 1, z - 0.03)};
  PipelineConfig cfg;
  const int apple = cv::countNonZero(r.ids == 0);
  const FruitBlob on = grow_on_surface(sphere, r.frame.depth_m, K, cfg.fruit, others, cfg.fruit.surface_grow);
  CHECK(cv::countNonZero(on.mask & (r.ids == 0)) >= 0.95 * apple);
  CHECK(cv::countNonZero(on.mask & (r.ids == 1)) == 0);
  cfg.fruit.surface_grow.same_fruit_joins = false;
  const FruitBlob off = grow_on_surface(sphere, r.frame.depth_m, K, cfg.fruit, others, cfg.fruit.surface_grow);
  CHECK(cv::countNonZero(off.mask & (r.ids == 0)) < 0.7 * apple);  // the colour blob's pixels stayed out
}

TEST_CASE("without depth, or with the key off, the mask stays as found", "[fruit][grow]") {
  const Intrinsics K = centred_camera(320, 240, 300);
  FruitBlob blob;
  blob.type = FruitType::Apple;
  blob.mask = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(blob.mask, cv::Point(160, 120), 15, 255, cv::FILLED);
  blob.bbox = cv::boundingRect(blob.mask);
  blob.area_px = cv::countNonZero(blob.mask);
  blob.depth_median_m = 0.8;
  const cv::Mat no_depth = cv::Mat::zeros(240, 320, CV_32FC1);
  SurfaceGrowConfig cfg;
  FruitSegmentationConfig fruit;
  CHECK(cv::countNonZero(grow_on_surface(blob, no_depth, K, fruit, {}, cfg).mask != blob.mask) == 0);
  const cv::Mat flat(240, 320, CV_32FC1, cv::Scalar(0.8f));
  cfg.enabled = false;
  CHECK(cv::countNonZero(grow_on_surface(blob, flat, K, fruit, {}, cfg).mask != blob.mask) == 0);
}

TEST_CASE("the apple's piece beyond a branch across it joins through the branch; off, it stays out", "[fruit][grow]") {
  std::mt19937 rng(5);
  // Depth noise 0.002 z^2 (sigma, m) on the D435-like camera, 0.001 z^2 on
  // the time-of-flight one. Beyond about 0.003 z^2 at 1.2 m the sphere's
  // centre, fitted to one side of the fruit, slides by 5-8 mm and the far
  // piece joins only in part (docs/method.md).
  for (const auto& [K, z, noise] : {std::tuple{centred_camera(640, 480, 615), 0.7, 0.002},
                                    std::tuple{centred_camera(1280, 720, 917), 1.2, 0.001}}) {
    RayScene s;
    s.K = K;
    s.background_z = z + 0.8;
    const Eigen::Vector3d c = backproject(K, 0.5 * K.width, 0.5 * K.height, z);
    s.ellipsoids.push_back({c, {0.037, 0.037, 0.037}, kRed});
    // A fruit behind the apple's rim and a branch 2 cm in front of it, across its centre.
    s.ellipsoids.push_back({c + Eigen::Vector3d(0.06, -0.03, 0.06), {0.037, 0.037, 0.037}, kRed});
    s.cylinders.push_back({c + Eigen::Vector3d(-0.2, -0.2, -0.06), c + Eigen::Vector3d(0.2, 0.2, -0.06), 0.01, {50, 60, 75}});
    Rendered r = render(s);
    add_depth_noise(r.frame.depth_m, rng, noise);
    const cv::Mat apple = r.ids == 0;
    // The colour found the side below the branch only.
    FruitBlob blob;
    blob.type = FruitType::Apple;
    blob.mask = apple.clone();
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u)
        if (u - 0.5 * K.width > v - 0.5 * K.height) blob.mask.at<uchar>(v, u) = 0;
    blob.bbox = cv::boundingRect(blob.mask);
    blob.area_px = cv::countNonZero(blob.mask);
    blob.depth_median_m = z - 0.025;
    PipelineConfig cfg;
    const FruitBlob on = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
    cfg.fruit.surface_grow.bridge_occluders = false;
    const FruitBlob off = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
    const double n = cv::countNonZero(apple);
    INFO("camera " << K.width << "x" << K.height << ": recall on " << cv::countNonZero(on.mask & apple) / n << ", off "
                   << cv::countNonZero(off.mask & apple) / n);
    CHECK(cv::countNonZero(off.mask & apple) < 0.7 * n);  // the branch parts the pieces
    CHECK(cv::countNonZero(on.mask & apple) >= 0.95 * n);
    // Neither the branch, the fruit behind nor the background joins.
    CHECK(cv::countNonZero(on.mask & ~apple) <= 0.01 * n);
  }
}

TEST_CASE("a sliver of the apple with no inside still grows over the apple's surface; off, it stays", "[fruit][grow]") {
  std::mt19937 rng(8);
  const Intrinsics K = centred_camera(640, 480, 615);
  const double z = 1.2;  // the expected radius is ~19 px, the edge band ~3 px
  RayScene s;
  s.K = K;
  s.background_z = z + 0.8;
  s.ellipsoids.push_back({backproject(K, 320, 240, z), {0.037, 0.037, 0.037}, kRed});
  Rendered r = render(s);
  add_depth_noise(r.frame.depth_m, rng, 0.002);
  const cv::Mat apple = r.ids == 0;
  // The colour found a 5 px strip across it (two branches hid the rest of its colour).
  cv::Mat strip = cv::Mat::zeros(apple.size(), CV_8UC1);
  apple(cv::Rect(0, 238, 640, 5)).copyTo(strip(cv::Rect(0, 238, 640, 5)));
  const FruitBlob blob = apple_blob(strip, z - 0.035);
  PipelineConfig cfg;
  const FruitBlob on = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
  cfg.fruit.surface_grow.sliver_min_points = 0;
  const FruitBlob off = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
  const double n = cv::countNonZero(apple);
  INFO("strip " << blob.area_px << " px; recall on " << cv::countNonZero(on.mask & apple) / n << ", off "
                << cv::countNonZero(off.mask & apple) / n);
  CHECK(cv::countNonZero(off.mask != blob.mask) == 0);
  CHECK(cv::countNonZero(on.mask & apple) >= 0.9 * n);
  CHECK(cv::countNonZero(on.mask & ~apple) <= 0.01 * n);
}

namespace {

// Stereo depth noise as a D435 makes it: sigma = 0.08 px subpixel x z^2 /
// (383 px, its depth imagers' focal length, x 5 cm baseline) = 0.0042 z^2,
// mostly correlated over a few pixels (a field at a quarter of the
// resolution, as the matcher's window leaves it) and partly per pixel, read
// in whole millimetres.
void add_stereo_noise(cv::Mat& depth_m, std::mt19937& rng) {
  std::normal_distribution<float> n01(0, 1);
  cv::Mat coarse(depth_m.rows / 4 + 2, depth_m.cols / 4 + 2, CV_32F), field;
  for (float& x : cv::Mat_<float>(coarse)) x = n01(rng);
  cv::resize(coarse, field, depth_m.size(), 0, 0, cv::INTER_LINEAR);
  field *= 1.6;  // bilinear interpolation of unit noise leaves a spread of ~0.6
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u) {
      float& d = depth_m.at<float>(v, u);
      if (d > 0) d = std::round((d + 0.0042f * d * d * (0.9f * field.at<float>(v, u) + 0.44f * n01(rng))) * 1000) / 1000;
    }
}

}  // namespace

TEST_CASE("a far apple's half grows back over its noisy surface; judged by the radius alone, it stays", "[fruit][grow]") {
  // A 74 mm apple at 1.4 m: a D435's noise there (8 mm) takes the fit's
  // RMS past 0.12 of the radius (4.5 mm).
  const Intrinsics K = centred_camera(640, 480, 615);
  int refused_by_radius = 0;
  for (const uint32_t seed : {21u, 22u, 23u, 24u}) {
    std::mt19937 rng(seed);
    const double z = 1.4;
    RayScene s;
    s.K = K;
    s.background_z = z + 0.8;
    s.ellipsoids.push_back({backproject(K, 320, 240, z), {0.037, 0.037, 0.037}, kRed});
    Rendered r = render(s);
    add_stereo_noise(r.frame.depth_m, rng);
    const cv::Mat apple = r.ids == 0;
    // The colour found its upper half (the lower one in shade).
    cv::Mat upper = apple.clone();
    upper(cv::Rect(0, 240, 640, 240)).setTo(0);
    const FruitBlob blob = apple_blob(upper, z - 0.03);
    PipelineConfig cfg;
    const FruitBlob on = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
    cfg.fruit.surface_grow.max_rms_noise_sigmas = 0;
    const FruitBlob off = grow_on_surface(blob, r.frame.depth_m, K, cfg.fruit, {}, cfg.fruit.surface_grow);
    const double n = cv::countNonZero(apple);
    INFO("seed " << seed << ": recall on " << cv::countNonZero(on.mask & apple) / n << ", off "
                 << cv::countNonZero(off.mask & apple) / n);
    // The noise pulls the fitted centre forward by about a centimetre, and
    // readings beyond the surface tolerance stay out: most, not all, of the
    // lower half joins.
    CHECK(cv::countNonZero(on.mask & apple) >= 0.6 * n);
    CHECK(cv::countNonZero(on.mask & ~apple) <= 0.01 * n);
    refused_by_radius += cv::countNonZero(off.mask != blob.mask) == 0 ? 1 : 0;
  }
  CHECK(refused_by_radius >= 3);  // the former rule refuses such fits
}
