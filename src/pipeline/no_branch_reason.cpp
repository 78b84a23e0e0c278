// Why no branch: the diagnosis of status no_branch (see no_branch_reason.hpp).
#include "pipeline/no_branch_reason.hpp"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace pushview {

NoBranchReason diagnose_no_branch(const FruitEstimate& fruit, const cv::Mat& depth_m,
                                  const std::vector<Segment3D>& lines) {
  const cv::Mat& vis = fruit.mask_visible;
  const cv::Mat& full = fruit.mask_full;
  if (depth_m.type() != CV_32FC1 || vis.size() != depth_m.size() || full.size() != depth_m.size() ||
      vis.type() != CV_8UC1 || full.type() != CV_8UC1)
    throw std::invalid_argument("diagnose_no_branch: masks must be CV_8UC1 of the depth's size");
  long hidden = 0, hidden_unread = 0, visible = 0, visible_read = 0;
  // Only the fruit's box holds pixels of either mask.
  const cv::Rect box = cv::boundingRect(full) | cv::boundingRect(vis);
  for (int r = box.y; r < box.y + box.height; ++r) {
    const float* z = depth_m.ptr<float>(r);
    const uchar* v = vis.ptr<uchar>(r);
    const uchar* f = full.ptr<uchar>(r);
    for (int c = box.x; c < box.x + box.width; ++c) {
      const bool read = z[c] > 0;  // a hole is 0; NaN reads as none too
      if (v[c]) ++visible, visible_read += read;
      else if (f[c]) ++hidden, hidden_unread += !read;
    }
  }
  if (hidden > 0 && hidden_unread >= kHiddenWithoutDepthShare * hidden)
    return visible_read >= kVisibleWithDepthShare * visible ? NoBranchReason::OccluderWithoutDepth
                                                             : NoBranchReason::FruitWithoutDepth;
  return lines.empty() ? NoBranchReason::NoLines : NoBranchReason::NoneInFront;
}

}  // namespace pushview
