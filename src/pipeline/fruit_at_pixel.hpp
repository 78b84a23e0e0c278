// Target choice with a requested pixel, the depth fallback: when no colour
// search (Sec. IV-A, frame-wide or in a window around the pixel) finds a
// fruit there, a RANSAC sphere of a plausible fruit radius through the depth
// readings around the pixel (RequestSphereConfig; docs/method.md, "A fruit
// found at the named pixel").
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_segmentation.hpp"

namespace pushview {

// The fruit at `px` (image pixels) of `hsv` (CV_8UC3, OpenCV HSV) and
// `depth_m` (CV_32FC1, metres, 0 = no reading), as a blob whose mask holds
// the readings on the fitted sphere; nullopt when no sphere passes. `type`
// set: only that type's plausible sizes and colours; unset: all three, the
// blob typed by the colour windows most of its pixels fall in. Deterministic
// (a fixed seed).
std::optional<FruitBlob> fruit_sphere_at(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                         const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                         const cv::Point2d& px);

// The search's config at the image centre without a named pixel
// (target.centre_sphere): `fruit` with the centre's evidence floors
// and order (target.centre_sphere_min_support_disc, _max_points,
// _nearest_centre).
FruitSegmentationConfig centre_sphere_config(const FruitSegmentationConfig& fruit, const TargetChoiceConfig& target);

}  // namespace pushview
