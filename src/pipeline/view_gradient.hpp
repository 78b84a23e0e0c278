// Sec. V-A, the view gradient: M-bar' = |M' - M-hat'|; the fruit is occluded
// when area(M-bar') / area(M') > r_o, and O_f is the unit vector from the
// completed centroid (u-hat'_c, v-hat'_c) to the centroid of M-bar'.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pipeline/config.hpp"

namespace pushview {

struct ViewGradient {
  double occlusion_ratio = 0.0;
  bool occluded = false;
  Eigen::Vector2d completed_centroid_px = Eigen::Vector2d::Zero();  // in the masks' pixel frame
  Eigen::Vector2d difference_centroid_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d o_f = Eigen::Vector2d::Zero();  // unit; zero when M-bar' is empty
};

// Eq. (centroid) on the non-zero pixels; (0,0) for an empty mask.
Eigen::Vector2d mask_centroid(const cv::Mat& mask);

ViewGradient view_gradient(const cv::Mat& visible, const cv::Mat& completed, const ViewGradientConfig& cfg);

}  // namespace pushview
