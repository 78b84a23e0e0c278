// Sec. V-B, first steps of Algorithm 1: branch pixels by colour (bark is
// brown to grey and little saturated; green leaves and fruit are excluded)
// and by depth (the tree in front of and around the fruit, not the far
// background), then the binary branch image.
#pragma once

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"

namespace pushview {

// hsv: CV_8UC3 (OpenCV ranges); depth_m: CV_32FC1; fruit_mask excluded
// (may be empty). max_depth_m bounds the depth of branch pixels.
cv::Mat segment_branches(const cv::Mat& hsv, const cv::Mat& depth_m, const cv::Mat& fruit_mask,
                         double max_depth_m, const BranchSegmentationConfig& cfg);

// The same on the BGR frame after colour constancy (colour_constancy.hpp,
// statistics over the pixels with depth in range): the windows then apply to
// the normalised colours. With colour.enabled false, the frame's own HSV.
cv::Mat segment_branches_bgr(const cv::Mat& bgr, const cv::Mat& depth_m, const cv::Mat& fruit_mask,
                             double max_depth_m, const ColourConstancyConfig& colour,
                             const BranchSegmentationConfig& cfg);

// The HSV image the colour rule reads: the frame after colour constancy
// (statistics over pixels with depth in (0, max_depth_m)), or its own HSV.
cv::Mat branch_hsv(const cv::Mat& bgr, const cv::Mat& depth_m, double max_depth_m, const ColourConstancyConfig& colour);

// Colour evidence fused with depth geometry (branch_depth.hpp): the colour
// rule's pixels (kept only near depth evidence when
// depth_cfg.colour_support_m > 0) united with the depth-ridge branch pixels.
// With depth_cfg.enabled false, exactly segment_branches_bgr.
cv::Mat segment_branches_fused(const cv::Mat& bgr, const cv::Mat& depth_m, const cv::Mat& fruit_mask,
                               const Intrinsics& K, double max_depth_m, const ColourConstancyConfig& colour,
                               const BranchSegmentationConfig& cfg, const BranchDepthConfig& depth_cfg);

}  // namespace pushview
