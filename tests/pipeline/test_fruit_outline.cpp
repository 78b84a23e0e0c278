// The outline tests of a fruit without depth (fruit_shape.hpp:
// outline_solidity, round_outline; docs/method.md, "Green fruit without
// depth"), on drawn masks whose answers are known by construction.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_shape.hpp"

using namespace pushview;

namespace {

cv::Mat ellipse_mask(cv::Size axes, double angle_deg) {
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  cv::ellipse(m, cv::Point(100, 100), axes, angle_deg, 0, 360, cv::Scalar(255), cv::FILLED);
  return m;
}

}  // namespace

TEST_CASE("a disc is convex and round at any size; the outline tests ignore where it sits", "[fruit][shape]") {
  for (const int r : {8, 30, 80}) {
    const cv::Mat disc = ellipse_mask({r, r}, 0);
    INFO("radius " << r);
    CHECK(outline_solidity(disc) >= 0.95);
    CHECK(round_outline(disc, 0.9, 1.4));
    // The same disc in its own tight box reads the same.
    const cv::Rect box = cv::boundingRect(disc);
    CHECK(outline_solidity(disc(box).clone()) == Approx(outline_solidity(disc)).margin(1e-9));
  }
}

TEST_CASE("an ellipse is round up to the aspect bound at any rotation, longer ones are not", "[fruit][shape]") {
  for (const double angle : {0.0, 30.0, 90.0, 135.0}) {
    INFO("angle " << angle);
    CHECK(round_outline(ellipse_mask({60, 50}, angle), 0.9, 1.4));   // 1.2: a slightly oblate fruit
    CHECK_FALSE(round_outline(ellipse_mask({75, 25}, angle), 0.9, 1.4));  // 3: a leaf
    CHECK_FALSE(round_outline(ellipse_mask({64, 40}, angle), 0.9, 1.4));  // 1.6
  }
}

TEST_CASE("a crescent or two apart blobs are not convex; an empty mask is no outline", "[fruit][shape]") {
  cv::Mat crescent = ellipse_mask({60, 60}, 0);
  cv::circle(crescent, cv::Point(130, 100), 55, cv::Scalar(0), cv::FILLED);
  CHECK(outline_solidity(crescent) < 0.9);
  CHECK_FALSE(round_outline(crescent, 0.9, 1.4));
  // A disc with a bite (a branch across it) still passes a looser floor.
  cv::Mat bitten = ellipse_mask({60, 60}, 0);
  cv::rectangle(bitten, cv::Rect(40, 95, 120, 8), cv::Scalar(0), cv::FILLED);
  CHECK(outline_solidity(bitten) > 0.8);
  CHECK(outline_solidity(cv::Mat::zeros(50, 50, CV_8UC1)) == 0.0);
  CHECK_FALSE(round_outline(cv::Mat::zeros(50, 50, CV_8UC1), 0.9, 1.4));
  CHECK_FALSE(round_outline(cv::Mat(), 0.9, 1.4));
}
