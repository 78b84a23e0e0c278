// D435 depth model: RMS noise, quantisation, minimum range, invalid band left
// of a near object.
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
