// The completion-estimator interface of Sec. IV-B: given the visible part of
// the fruit inside the ROI, predict where the whole fruit projects.
// Implementations: EllipseCompletion (geometric, Hypothesis 2, this folder)
// and the paper's U-Net (src/learn/). Both see the same ROI at native pixel
// resolution and resize internally as they need (the U-Net to 56x56).
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace pushview {

struct CompletionInput {
  cv::Mat visible_mask;   // CV_8UC1, ROI size, 255 = segmented visible fruit (M')
  cv::Mat depth_m;        // CV_32FC1, ROI size, scene depth in metres, 0 = no reading
  cv::Mat occluder_mask;  // CV_8UC1, ROI size, 255 = something in front of the fruit
                          // (nearer depth, branch or leaf pixels): the shared boundary
  double fruit_depth_m = 0.0;  // robust (median) depth of the visible fruit
  double expected_diameter_px = 0.0;  // prior from the fruit profile and depth, 0 = unknown
};

struct CompletionOutput {
  cv::Mat full_mask;  // CV_8UC1, ROI size, 255 = estimated complete fruit (M-hat')
};

class CompletionEstimator {
 public:
  virtual ~CompletionEstimator() = default;
  virtual std::string name() const = 0;
  // Must not throw on an empty or tiny visible mask: return an empty full_mask
  // (all zeros) instead.
  virtual CompletionOutput complete(const CompletionInput& in) const = 0;
};

}  // namespace pushview
