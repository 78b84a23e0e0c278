// Sec. IV-A, partial fruit segmentation: HSV thresholds derived from the
// hue/saturation histograms per fruit profile, connected blobs, and the
// choice of the target fruit.
//
// Target rule (documented in README): among the blobs of every profile (or
// of the requested type only), pieces of one fruit that an occluder cut
// apart are merged (same depth within merge_depth_m, closer than the
// profile's diameter); the target is the fruit with the largest visible area
// weighted by centrality, area * (1 - 0.5 * r / r_max), r the distance of its
// centre to the image centre.
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "pipeline/camera.hpp"
#include "pipeline/config.hpp"

namespace pushview {

struct HueBand {
  double lo = 0, hi = 0;  // inclusive; lo > hi wraps through 0
  double sat_min = 0, val_min = 0;
};

struct FruitBlob {
  FruitType type = FruitType::Orange;
  cv::Mat mask;             // CV_8UC1 full image, 255 = visible fruit (M)
  cv::Rect bbox;
  double area_px = 0;
  double depth_median_m = 0;  // D_f: median depth of the segmented pixels
  HueBand band;
};

const FruitProfile& profile_for(const FruitSegmentationConfig& cfg, FruitType t);

// The hue band of a profile from the image's hue histogram (pixels with
// saturation and value above the profile's floors). Empty optional when the
// window holds too few pixels.
std::optional<HueBand> derive_hue_band(const cv::Mat& hsv, const FruitProfile& p, const FruitSegmentationConfig& cfg);

// Binary mask of the pixels inside a band (CV_8UC1, 0/255).
cv::Mat band_mask(const cv::Mat& hsv, const HueBand& band);

// The whole stage. `type` restricts the search to one profile.
std::optional<FruitBlob> segment_target_fruit(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                              const FruitSegmentationConfig& cfg,
                                              std::optional<FruitType> type);

}  // namespace pushview
