// The depth check of 3D branch lines (docs/method.md, "Lines that stand
// out"; after Algorithm 1 of Sec. V-B, or the RANSAC baseline): a branch is
// a thin structure standing in front of what is behind it, so a line whose
// sides lie at its own depth was found on a surface (a trunk's bark, a
// wall, a leaf or a fruit), not on a branch. See LineSupportConfig.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

// Share of the line's samples that stand out, over the samples that tell;
// -1 when no sample tells (all hidden, without depth or outside the image).
// line in the camera frame; depth_m: CV_32FC1, 0 = no reading.
double line_stand_out_share(const Segment3D& line, const cv::Mat& depth_m, const Intrinsics& K,
                            const LineSupportConfig& cfg);

// The sample step of the line checks (line_support, line_crossing) from a
// configured one: 0 or less is the default 1 cm, and under 1 mm is 1 mm (a
// config may set any number, and the checks count their steps in an int).
double line_sample_step_m(double configured_m);

// The lines that stand out (share >= cfg.min_share, or no sample tells:
// nothing says the line is not a branch); all of them when disabled. The
// others, with their shares, are appended to `dropped` when given.
std::vector<Segment3D> keep_lines_standing_out(const std::vector<Segment3D>& lines, const cv::Mat& depth_m,
                                               const Intrinsics& K, const LineSupportConfig& cfg,
                                               std::vector<DroppedLine>* dropped = nullptr);

}  // namespace pushview
