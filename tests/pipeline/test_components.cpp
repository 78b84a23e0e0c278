// Connected components with area and box (pipeline/components.hpp): the
// same labels, areas and boxes as OpenCV's connectedComponentsWithStats, on
// random masks of every density, empty and full masks, and odd sizes.
#include <random>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "pipeline/components.hpp"

using namespace pushview;

namespace {

void require_as_opencv(const cv::Mat& mask) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const Components got = connected_components(mask);
  REQUIRE(got.count() == n);
  REQUIRE(cv::countNonZero(got.labels != labels) == 0);
  REQUIRE(got.stats[0].area == stats.at<int>(0, cv::CC_STAT_AREA));
  for (int l = 1; l < n; ++l) {
    const ComponentStats& s = got.stats[static_cast<size_t>(l)];
    REQUIRE(s.area == stats.at<int>(l, cv::CC_STAT_AREA));
    REQUIRE(s.box == cv::Rect(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                              stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT)));
  }
}

}  // namespace

TEST_CASE("connected components: labels, areas and boxes as connectedComponentsWithStats", "[components][property]") {
  std::mt19937 rng(23);
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(64, 48), cv::Size(241, 239)}) {
    for (const double density : {0.0, 0.05, 0.3, 0.6, 1.0}) {
      cv::Mat mask(size, CV_8UC1);
      std::bernoulli_distribution on(density);
      for (int r = 0; r < mask.rows; ++r)
        for (int c = 0; c < mask.cols; ++c) mask.at<uchar>(r, c) = on(rng) ? 255 : 0;
      require_as_opencv(mask);
    }
  }
  // Shapes: a ring (one component round a hole), two discs, a diagonal line.
  cv::Mat shapes = cv::Mat::zeros(120, 160, CV_8UC1);
  cv::circle(shapes, {40, 60}, 30, cv::Scalar(255), 5);
  cv::circle(shapes, {110, 30}, 12, cv::Scalar(255), cv::FILLED);
  cv::circle(shapes, {120, 90}, 9, cv::Scalar(255), cv::FILLED);
  cv::line(shapes, {0, 119}, {60, 0}, cv::Scalar(7), 1);  // any non-zero value is foreground
  require_as_opencv(shapes);
}
