// The frame at a working resolution for the branch stages (Sec. V-B and
// Algorithm 1 run on it; docs/method.md, "Branches at a working
// resolution"). Their thresholds are metric or relative to the frame, so a
// frame whose focal length exceeds the one they were measured at gains no
// branch evidence from the extra pixels, only work: a registered
// time-of-flight depth at 1920x1080 is upsampled from a coarser sensor.
#pragma once

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/result.hpp"

namespace pushview {

// The scale (<= 1) that brings the frame's mean focal length down to
// work_focal_px; 1 when it is no longer, or work_focal_px <= 0 (full
// resolution).
double working_scale(const Intrinsics& K, double work_focal_px);

// The camera of an image resized from K's size to `size`: focal lengths
// scaled per axis, the principal point moved so that pixel centres map to
// pixel centres ((c + 0.5) s - 0.5).
Intrinsics intrinsics_at_size(const Intrinsics& K, cv::Size size);

// The frame resized by `scale`: colour by area averaging (as a sensor of
// fewer pixels sees it), depth by the nearest reading (no depth is mixed
// across an edge, and holes stay holes), and its camera (intrinsics_at_size).
Frame frame_at_scale(const Frame& f, double scale);

// A mask resized to `size`, set wherever any of its pixels under a target
// pixel is set (a fruit stays out of the branch mask whole). Empty stays empty.
cv::Mat mask_at_size(const cv::Mat& mask, cv::Size size);

// A segment in the pixels of camera `from` as the pixels of camera `to`
// (the same view at another size).
Segment2D segment_between(const Segment2D& s, const Intrinsics& from, const Intrinsics& to);

}  // namespace pushview
