// D435 depth model: RMS noise, quantisation, minimum range, invalid band left
// of a near object, foreground fattening, mixed pixels.
#include <catch2/catch.hpp>

#include <opencv2/core.hpp>

#include "sim/depth_noise.hpp"

using namespace pushview::sim;

TEST_CASE("depth noise follows sigma(z) = z^2 s / (f B), in millimetres") {
  CHECK(depth_sigma_m(1.0) == Approx(0.08 / (383.0 * 0.05)));
  pushview::Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(2.0f));
  const cv::Mat d = simulate_depth(z, K, 7);
  REQUIRE(d.type() == CV_16UC1);
  cv::Mat df;
  d.convertTo(df, CV_64F, K.depth_scale_m);
  cv::Scalar mean, sd;
  cv::meanStdDev(df, mean, sd, d > 0);
  CHECK(mean[0] == Approx(2.0).margin(0.002));
  CHECK(sd[0] == Approx(depth_sigma_m(2.0)).epsilon(0.3));
  CHECK(cv::countNonZero(d) > 0.97 * d.total());
}

TEST_CASE("no depth nearer than 0.28 m or where nothing was drawn") {
  pushview::Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(0.25f));
  z(cv::Rect(0, 0, 640, 100)).setTo(0.0f);
  CHECK(cv::countNonZero(simulate_depth(z, K, 1)) == 0);
}

TEST_CASE("invalid band left of a near object, as wide as the disparity step") {
  pushview::Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(1.0f));
  z(cv::Rect(320, 0, 320, 480)).setTo(0.5f);  // near object on the right half
  const cv::Mat d = simulate_depth(z, K, 3);
  const double band = K.fx * 0.05 * (1 / 0.5 - 1 / 1.0);  // ~31 px
  const int row = 240;
  int zeros_in_band = 0, zeros_far = 0;
  for (int x = 320 - int(band) + 2; x < 319; ++x) zeros_in_band += d.at<uint16_t>(row, x) == 0;
  for (int x = 100; x < 250; ++x) zeros_far += d.at<uint16_t>(row, x) == 0;
  CHECK(zeros_in_band == 319 - (320 - int(band) + 2));
  CHECK(zeros_far < 5);
  CHECK(d.at<uint16_t>(row, 400) == Approx(500).margin(5));
}

TEST_CASE("foreground fattening: the background beside a near bar reads the bar's depth, only when asked") {
  pushview::Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(1.0f));
  z(cv::Rect(300, 0, 6, 480)).setTo(0.5f);  // a near branch, 6 px wide, on a wall
  DepthModel fat = d435_depth_model();
  fat.fatten_px = 2;
  const cv::Mat plain = simulate_depth(z, K, 5), fattened = simulate_depth(z, K, 5, fat);
  auto near_rows = [](const cv::Mat& d, int x) {
    int n = 0;
    for (int r = 0; r < d.rows; ++r) n += std::abs(int(d.at<uint16_t>(r, x)) - 500) < 15;
    return n;
  };
  // One pixel right of the bar: inside the fattened band, away from its new edge.
  CHECK(near_rows(plain, 306) == 0);
  CHECK(near_rows(fattened, 306) > 0.95 * 480);
  // Beyond the band the wall reads the wall, and the bar itself the bar.
  CHECK(near_rows(fattened, 310) == 0);
  CHECK(near_rows(fattened, 303) > 0.95 * 480);
  // Far from the bar the wall reads the wall (the noise draws differ: one stream).
  const cv::Mat far = fattened(cv::Rect(400, 0, 200, 480));
  CHECK(cv::mean(far, far > 0)[0] == Approx(1000).margin(2));
  CHECK(cv::countNonZero(far) > 0.97 * far.total());
}

TEST_CASE("mixed pixels: a time-of-flight silhouette reads between its two sides, only when asked") {
  pushview::Intrinsics K;
  cv::Mat z(480, 640, CV_32F, cv::Scalar(2.0f));
  z(cv::Rect(200, 140, 240, 200)).setTo(0.8f);  // a near board on a far wall
  DepthModel mixed = azure_kinect_depth_model();
  mixed.mixed_p = 1.0;
  const cv::Mat plain = simulate_depth(z, K, 9, azure_kinect_depth_model()), flying = simulate_depth(z, K, 9, mixed);
  auto between = [](const cv::Mat& d) { return cv::countNonZero((d > 850) & (d < 1950)); };
  CHECK(between(plain) == 0);
  // The board's outline is about 880 px long, two pixels wide on each side;
  // 30 % of those are kept (edge_drop_p 0.7), and each reads between.
  CHECK(between(flying) > 300);
  // Inside the board and on the open wall nothing changes.
  const cv::Rect inner(220, 160, 200, 160), wall(20, 20, 150, 100);
  CHECK(cv::countNonZero(plain(inner) != flying(inner)) == 0);
  CHECK(cv::countNonZero(plain(wall) != flying(wall)) == 0);
}
