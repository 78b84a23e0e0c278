// Sec. V-B and Algorithm 1 for the chosen fruit: the branch mask (colour
// after colour constancy, fused with the depth ridges), the 2D Hough, the 3D
// lines (Algorithm 1 or the RANSAC baseline) and the lines that stand out
// in the depth, on the frame at its working resolution (docs/method.md,
// "Branches at a working resolution").
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/stage_clock.hpp"

namespace pushview {

// Appends the frame's 2D segments and 3D lines to r: branch pixels nearer
// than max_depth and outside fruit_mask (empty: none kept out). `hsv` is
// the frame's HSV, read by the printed colour-only rule only.
void detect_lines(PipelineResult& r, const cv::Mat& hsv, const Frame& f, const cv::Mat& fruit_mask, double max_depth,
                  const PipelineConfig& cfg, StageClock& clock);

// No fruit is a branch: the target's pixels and every fruit-shaped candidate's.
cv::Mat branch_exclusion(const FruitBlob& target, const std::vector<FruitBlob>& candidates, const Frame& f,
                         const PipelineConfig& cfg);

}  // namespace pushview
