// Area averaging by separable passes (area_resize.hpp): the means of
// cv::INTER_AREA within one grey level at integer and non-integer scales,
// a mask that keeps every pixel that covered any set input, and its
// preconditions.
#include <catch2/catch.hpp>

#include <random>

#include <opencv2/imgproc.hpp>

#include "pipeline/area_resize.hpp"

using namespace pushview;

namespace {

cv::Mat noise_image(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

int max_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &mx);
  return static_cast<int>(mx);
}

}  // namespace

TEST_CASE("area_downsample gives INTER_AREA's means within one level, at any scale down", "[area_resize]") {
  const cv::Mat bgr = noise_image(217, 331, CV_8UC3, 7);
  const cv::Mat grey = noise_image(217, 331, CV_8UC1, 8);
  for (const cv::Size s : {cv::Size(331, 217), cv::Size(224, 147), cv::Size(165, 108), cv::Size(100, 73),
                           cv::Size(330, 216), cv::Size(60, 200), cv::Size(1, 1)}) {
    INFO(s.width << "x" << s.height);
    for (const cv::Mat& src : {bgr, grey}) {
      cv::Mat ref;
      cv::resize(src, ref, s, 0, 0, cv::INTER_AREA);
      const cv::Mat ours = area_downsample(src, s);
      REQUIRE(ours.size() == s);
      REQUIRE(ours.type() == src.type());
      CHECK(max_difference(ours, ref) <= 1);
    }
  }
  // The same size is the image itself.
  CHECK(max_difference(area_downsample(bgr, bgr.size()), bgr) == 0);
}

TEST_CASE("a mask averaged down keeps every pixel a set input pixel lay under", "[area_resize]") {
  cv::Mat m = cv::Mat::zeros(1080, 1920, CV_8UC1);
  m.at<uchar>(500, 901) = 255;  // one pixel
  cv::circle(m, cv::Point(300, 300), 40, 255, cv::FILLED);
  const cv::Size s(1298, 730);
  cv::Mat ref;
  cv::resize(m, ref, s, 0, 0, cv::INTER_AREA);
  const cv::Mat ours = area_downsample(m, s) > 0;
  CHECK(cv::countNonZero(ours != (ref > 0)) == 0);
  CHECK(ours.at<uchar>(static_cast<int>(500 * 730.0 / 1080), static_cast<int>(901 * 1298.0 / 1920)) > 0);
}

TEST_CASE("area_downsample refuses other types and larger sizes", "[area_resize]") {
  const cv::Mat m(20, 30, CV_8UC1, cv::Scalar(9));
  CHECK_THROWS_AS(area_downsample(m, cv::Size(31, 20)), std::invalid_argument);
  CHECK_THROWS_AS(area_downsample(m, cv::Size(0, 10)), std::invalid_argument);
  CHECK_THROWS_AS(area_downsample(cv::Mat(20, 30, CV_32FC1), cv::Size(10, 10)), std::invalid_argument);
  CHECK_THROWS_AS(area_downsample(cv::Mat(20, 30, CV_8UC4), cv::Size(10, 10)), std::invalid_argument);
}
