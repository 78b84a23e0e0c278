// Why Sec. VI's decision found no branch to push for an occluded fruit
// (status no_branch; docs/format.md, "no_branch_reason"; docs/method.md,
// "Why no branch"). A diagnosis only: it changes no line and no push.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/result.hpp"

namespace pushview {

// Share of the hidden part's pixels without a reading, and of the visible
// part's, at or above which the occluder is taken as unread by the sensor.
inline constexpr double kHiddenWithoutDepthShare = 0.5;
inline constexpr double kVisibleWithDepthShare = 0.5;

// When at least kHiddenWithoutDepthShare of the hidden part (mask_full
// without mask_visible) reads no depth, whatever covers the fruit left
// Algorithm 1 nothing to fit: OccluderWithoutDepth when at least
// kVisibleWithDepthShare of the visible part reads one, FruitWithoutDepth
// when it does not either. Otherwise NoLines (no 3D line) or NoneInFront
// (lines, none near the view in front of the fruit).
// Preconditions: both masks CV_8UC1 of depth_m's size, depth_m CV_32FC1.
NoBranchReason diagnose_no_branch(const FruitEstimate& fruit, const cv::Mat& depth_m,
                                  const std::vector<Segment3D>& lines);

}  // namespace pushview
