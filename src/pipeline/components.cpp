// Connected components with area and box (see components.hpp).
#include "pipeline/components.hpp"

#include <algorithm>
#include <climits>

#include <opencv2/imgproc.hpp>

namespace pushview {

Components connected_components(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  Components out;
  const int n = cv::connectedComponents(mask, out.labels, 8, CV_32S);
  std::vector<int> x0(static_cast<size_t>(n), INT_MAX), y0(static_cast<size_t>(n), INT_MAX);
  std::vector<int> x1(static_cast<size_t>(n), -1), y1(static_cast<size_t>(n), -1);
  out.stats.assign(static_cast<size_t>(n), ComponentStats{});
  int foreground = 0;
  for (int r = 0; r < out.labels.rows; ++r) {
    const int* l = out.labels.ptr<int>(r);
    for (int c = 0; c < out.labels.cols; ++c) {
      const size_t k = static_cast<size_t>(l[c]);
      if (k == 0) continue;
      ++foreground;
      ++out.stats[k].area;
      // Rows arrive in order: the first row seen is the top, the last the bottom.
      if (y0[k] == INT_MAX) y0[k] = r;
      y1[k] = r;
      x0[k] = std::min(x0[k], c);
      x1[k] = std::max(x1[k], c);
    }
  }
  out.stats[0].area = static_cast<int>(mask.total()) - foreground;
  for (size_t k = 1; k < out.stats.size(); ++k)
    if (out.stats[k].area > 0) out.stats[k].box = cv::Rect(x0[k], y0[k], x1[k] - x0[k] + 1, y1[k] - y0[k] + 1);
  return out;
}

cv::Mat components_touching(const cv::Mat& mask, const cv::Mat& seed) {
  CV_Assert(mask.type() == CV_8UC1 && seed.type() == CV_8UC1 && seed.size() == mask.size());
  cv::Mat labels;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<uchar> keep(static_cast<size_t>(n), 0);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const uchar* s = seed.ptr<uchar>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (l[c] > 0 && s[c]) keep[static_cast<size_t>(l[c])] = 1;
  }
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    uchar* o = out.ptr<uchar>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (keep[static_cast<size_t>(l[c])]) o[c] = 255;
  }
  return out;
}

cv::Mat distance_inside(const cv::Mat& mask_box) {
  cv::Mat padded, dist;
  cv::copyMakeBorder(mask_box, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::distanceTransform(padded, dist, cv::DIST_L2, 3);
  return dist(cv::Rect(1, 1, mask_box.cols, mask_box.rows)).clone();
}

InscribedDisc largest_inscribed_disc(const cv::Mat& mask_box) {
  InscribedDisc d;
  if (mask_box.empty()) return d;
  cv::minMaxLoc(distance_inside(mask_box), nullptr, &d.radius_px, nullptr, &d.centre);
  return d;
}

}  // namespace pushview
