// The frame at a working resolution for the branch stages (see working_resolution.hpp).
#include "pipeline/working_resolution.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/area_resize.hpp"

namespace pushview {

double working_scale(const Intrinsics& K, double work_focal_px) {
  const double f = 0.5 * (K.fx + K.fy);
  if (!(work_focal_px > 0) || !(f > work_focal_px)) return 1.0;
  return work_focal_px / f;
}

Intrinsics intrinsics_at_size(const Intrinsics& K, cv::Size size) {
  const double sx = static_cast<double>(size.width) / K.width, sy = static_cast<double>(size.height) / K.height;
  Intrinsics out = K;
  out.width = size.width;
  out.height = size.height;
  out.fx = K.fx * sx;
  out.fy = K.fy * sy;
  out.cx = (K.cx + 0.5) * sx - 0.5;
  out.cy = (K.cy + 0.5) * sy - 0.5;
  return out;
}

Frame frame_at_scale(const Frame& f, double scale) {
  const cv::Size size(std::max(1, static_cast<int>(std::lround(f.bgr.cols * scale))),
                      std::max(1, static_cast<int>(std::lround(f.bgr.rows * scale))));
  Frame out;
  if (size.width <= f.bgr.cols && size.height <= f.bgr.rows)
    out.bgr = area_downsample(f.bgr, size);  // INTER_AREA's means, three times as fast (area_resize.hpp)
  else
    cv::resize(f.bgr, out.bgr, size, 0, 0, cv::INTER_AREA);
  cv::resize(f.depth_m, out.depth_m, size, 0, 0, cv::INTER_NEAREST_EXACT);
  Intrinsics K = f.K;
  K.width = f.bgr.cols;  // the image's own size, whatever the camera record says
  K.height = f.bgr.rows;
  out.K = intrinsics_at_size(K, size);
  return out;
}

cv::Mat mask_at_size(const cv::Mat& mask, cv::Size size) {
  if (mask.empty()) return mask;
  if (mask.type() == CV_8UC1 && size.width <= mask.cols && size.height <= mask.rows)
    return area_downsample(mask, size) > 0;
  cv::Mat out;
  cv::resize(mask, out, size, 0, 0, cv::INTER_AREA);
  return out > 0;
}

Segment2D segment_between(const Segment2D& s, const Intrinsics& from, const Intrinsics& to) {
  auto map = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() - from.cx) / from.fx * to.fx + to.cx, (p.y() - from.cy) / from.fy * to.fy + to.cy);
  };
  return Segment2D{map(s.p0_px), map(s.p1_px)};
}

}  // namespace pushview
