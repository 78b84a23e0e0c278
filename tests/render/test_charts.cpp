// Tests of render/charts: plots render off-screen, non-blank, in the series colours.
#include <catch2/catch.hpp>

#include <cstdlib>

#include <opencv2/imgcodecs.hpp>

#include "render/charts.hpp"

using pushview::render::Series;

namespace {
// Pixels close to an RGB colour.
int count_colour(const cv::Mat& bgr, int r, int g, int b, int tol = 30) {
  cv::Mat m;
  cv::inRange(bgr, cv::Scalar(b - tol, g - tol, r - tol), cv::Scalar(b + tol, g + tol, r + tol), m);
  return cv::countNonZero(m);
}
int count_non_white(const cv::Mat& bgr) {
  cv::Mat m;
  cv::inRange(bgr, cv::Scalar(250, 250, 250), cv::Scalar(255, 255, 255), m);
  return int(bgr.total()) - cv::countNonZero(m);
}
}  // namespace

TEST_CASE("scatter plot renders markers of distinct colours on white") {
  unsetenv("DISPLAY");
  std::vector<Series> s = {{"apple", {0.2, 0.4, 0.6, 0.8}, {0.3, 0.5, 0.6, 0.9}},
                           {"lemon", {0.3, 0.5, 0.7}, {0.2, 0.4, 0.8}}};
  cv::Mat img = pushview::render::scatter_plot("Completion IoU vs visible fraction", "visible fraction",
                                               "completion IoU", s, 640, 400);
  if (std::getenv("PUSHVIEW_TEST_SAVE")) cv::imwrite("test_scatter.png", img);
  REQUIRE(img.type() == CV_8UC3);
  REQUIRE(img.cols == 640);
  REQUIRE(img.rows == 400);
  CHECK(img.at<cv::Vec3b>(2, 2) == cv::Vec3b(255, 255, 255));  // white background
  CHECK(count_non_white(img) > 2000);                          // axes, text, markers
  CHECK(count_colour(img, 31, 119, 180) > 40);                 // first series (blue)
  CHECK(count_colour(img, 255, 127, 14) > 40);                 // second series (orange)
  CHECK(count_colour(img, 10, 10, 10, 40) > 200);              // dark text
  CHECK_THROWS_AS(pushview::render::scatter_plot("", "", "", {{"bad", {1, 2}, {1}}}), std::invalid_argument);
}

TEST_CASE("bar chart renders grouped bars") {
  unsetenv("DISPLAY");
  std::vector<std::string> cats = {"sunny", "overcast", "shade", "dusk", "backlit"};
  std::vector<Series> s = {{"recall", {}, {0.8, 0.9, 0.7, 0.6, 0.5}},
                           {"precision", {}, {0.7, 0.85, 0.75, 0.65, 0.4}}};
  cv::Mat img = pushview::render::bar_chart("Line recall by lighting", cats, "score", s, 640, 400);
  if (std::getenv("PUSHVIEW_TEST_SAVE")) cv::imwrite("test_bars.png", img);
  REQUIRE(img.size() == cv::Size(640, 400));
  CHECK(count_colour(img, 31, 119, 180, 8) > 2000);  // solid bars of series 1
  CHECK(count_colour(img, 255, 127, 14, 8) > 2000);  // and series 2
  // Empty input still gives a (blank-axes) white image.
  cv::Mat empty = pushview::render::bar_chart("nothing", {}, "y", {}, 320, 200);
  CHECK(empty.size() == cv::Size(320, 200));
  CHECK_THROWS_AS(pushview::render::bar_chart("", cats, "", {{"short", {}, {1, 2}}}), std::invalid_argument);
}
