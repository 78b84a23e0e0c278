// Geometric completion under Hypothesis 2 (the fruit is an ellipse in the
// image): fit an ellipse to the fruit's own silhouette boundary only,
// leaving out the boundary it shares with an occluder (contour points next
// to occluder pixels or the ROI border outside the image), then complete the
// mask as ellipse ∪ visible. A stand-in for the U-Net of Sec. IV-B behind the
// same interface.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/completion.hpp"
#include "pipeline/config.hpp"

namespace pushview {

class EllipseCompletion : public CompletionEstimator {
 public:
  explicit EllipseCompletion(EllipseCompletionConfig cfg = {}) : cfg_(cfg) {}
  std::string name() const override { return "ellipse"; }
  CompletionOutput complete(const CompletionInput& in) const override;

 private:
  EllipseCompletionConfig cfg_;
};

// The contour points of `visible` that are the fruit's own boundary (not
// within margin_px of an occluder pixel).
std::vector<cv::Point2f> own_boundary_points(const cv::Mat& visible, const cv::Mat& occluder, int margin_px);

}  // namespace pushview
