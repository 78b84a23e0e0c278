// Sec. V-A, view gradient (see view_gradient.hpp).
#include "pipeline/view_gradient.hpp"

#include <opencv2/imgproc.hpp>

namespace pushview {

Eigen::Vector2d mask_centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0) return Eigen::Vector2d::Zero();
  return {m.m10 / m.m00, m.m01 / m.m00};
}

ViewGradient view_gradient(const cv::Mat& visible, const cv::Mat& completed, const ViewGradientConfig& cfg) {
  ViewGradient g;
  cv::Mat diff;
  cv::bitwise_xor(visible > 0, completed > 0, diff);
  const double a_vis = cv::countNonZero(visible);
  const double a_diff = cv::countNonZero(diff);
  g.occlusion_ratio = a_vis > 0 ? a_diff / a_vis : 0.0;
  g.occluded = g.occlusion_ratio > cfg.r_o;
  g.completed_centroid_px = mask_centroid(completed);
  if (a_diff > 0) {
    g.difference_centroid_px = mask_centroid(diff);
    const Eigen::Vector2d d = g.difference_centroid_px - g.completed_centroid_px;
    if (d.norm() > 1e-9) g.o_f = d.normalized();
  }
  return g;
}

}  // namespace pushview
