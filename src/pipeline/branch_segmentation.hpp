// Sec. V-B, first steps of Algorithm 1: branch pixels by colour (bark is
// brown to grey and little saturated; green leaves and fruit are excluded)
// and by depth (the tree in front of and around the fruit, not the far
// background), then the binary branch image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_segmentation.hpp"

namespace pushview {

// The pixels no branch may take (docs/method.md, "Fruit kept out of the
// branch mask"): the target's, and those of every other candidate that is
// fruit-shaped, its largest inscribed disc at least min_inscribed_diameters
// of the fruit's expected diameter at its depth (0: every candidate). A thin
// blob of fruit hue along a light-brown branch is bark.
cv::Mat fruit_pixels_for_branches(const FruitBlob& target, const std::vector<FruitBlob>& candidates,
                                  const Intrinsics& K, const FruitSegmentationConfig& fruit,
                                  double min_inscribed_diameters);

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
// With depth_cfg.enabled false, exactly segment_branches_bgr. The colour
// rule reads depth_m; the geometry reads depth_geometry_m, which is
// depth_for_branches(depth_m, depth_cfg) (the caller keeps it for the 3D
// lines).
cv::Mat segment_branches_fused(const cv::Mat& bgr, const cv::Mat& depth_m, const cv::Mat& depth_geometry_m,
                               const cv::Mat& fruit_mask, const Intrinsics& K, double max_depth_m,
                               const ColourConstancyConfig& colour, const BranchSegmentationConfig& cfg,
                               const BranchDepthConfig& depth_cfg);

}  // namespace pushview
