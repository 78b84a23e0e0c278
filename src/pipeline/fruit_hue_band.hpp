// Sec. IV-A, the fruit's hue band from the frame's own histograms: "we
// determine the fruit's values" from the hue and saturation histograms of
// the pixels in a profile's window (docs/method.md, stage 1).
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/config.hpp"

namespace pushview {

struct HueBand {
  double lo = 0, hi = 0;  // inclusive; lo > hi wraps through 0
  double sat_min = 0, val_min = 0;
};

// The hue band of a profile from the image's hue histogram (pixels with
// saturation and value above the profile's floors). Empty optional when the
// window holds too few pixels.
std::optional<HueBand> derive_hue_band(const cv::Mat& hsv, const FruitProfile& p, const FruitSegmentationConfig& cfg);

// Otsu's threshold on a 256-bin histogram, with the two classes' pixel
// counts and means (class "lo" is [0, threshold]).
struct OtsuSplit {
  int threshold = 0;
  double count_lo = 0, count_hi = 0, mean_lo = 0, mean_hi = 0;
};
OtsuSplit otsu_split(const double (&hist)[256]);

// The hue bands of the smaller modes of a (non-wrapping) window's hue
// histogram, beside its main peak: each mode whose valleys towards its
// neighbouring peaks fall below shape.hue_mode_valley of its height, at most
// shape.hue_modes_max, largest first, each band as derive_hue_band makes it
// within the mode's catchment. Empty when the window has one mode.
std::vector<HueBand> secondary_hue_bands(const cv::Mat& hsv, const FruitProfile& p, const FruitSegmentationConfig& cfg);

// Binary mask of the pixels inside a band (CV_8UC1, 0/255).
cv::Mat band_mask(const cv::Mat& hsv, const HueBand& band);

}  // namespace pushview
