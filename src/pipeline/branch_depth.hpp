// Branch pixels from depth geometry beside colour (docs/method.md, "Branch
// depth ridges"; Sec. V-B finds bark by colour only): a branch is a thin,
// elongated structure standing in front of what is behind it. A pixel is a
// depth ridge when, along at least one of four image directions, the depth
// at a metric side offset on BOTH sides is deeper than the pixel's by a
// margin (or has no reading: sky, out of range); the offset in pixels is
// offset_m * f / z at the pixel's own depth, so it holds for any camera and
// resolution. Two offsets cover thin and thick branches. Ridge pixels of
// leaf colour or on a fruit are dropped, then connected pieces that are not
// branch-shaped (wider than max_width_m, or not elongated: leaves, fruit,
// broad surfaces) are removed.
#pragma once

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"

namespace pushview {

// The depth the branch geometry reads: the 5x5 median of depth_m when
// cfg.median_filter (single-pixel speckle on a far surface would otherwise
// pass the two-sided ridge test by chance), else depth_m itself. A new
// image: depth_m is not changed.
cv::Mat depth_for_branches(const cv::Mat& depth_m, const BranchDepthConfig& cfg);

// depth_m: CV_32FC1, 0 = no reading. Returns CV_8UC1, 255 = ridge pixel
// (before the leaf, fruit and shape filters), on depth_for_branches(depth_m).
cv::Mat depth_ridges(const cv::Mat& depth_m, const Intrinsics& K, double max_depth_m, const BranchDepthConfig& cfg);

// Removes from `mask` its parts wider than max_width_m (metric, at each
// pixel's depth): the union of the inscribed discs of diameter >= that
// width. In place.
void remove_wide_parts(cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K, double max_width_m);

// Branch-shaped pixels of `mask`: its wide parts removed, then connected
// pieces kept when their length (area over twice the largest inscribed
// radius) is at least min_length_m and min_elongation widths. In place.
void keep_branch_shaped(cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K, const BranchDepthConfig& cfg);

// The branch pixels the depth geometry finds: ridges, minus fruit and
// leaf-coloured pixels (hsv, OpenCV ranges; may be empty), branch-shaped.
cv::Mat branch_pixels_from_depth(const cv::Mat& depth_m, const cv::Mat& hsv, const cv::Mat& fruit_mask,
                                 const Intrinsics& K, double max_depth_m, const BranchSegmentationConfig& colour,
                                 const BranchDepthConfig& cfg);

}  // namespace pushview
