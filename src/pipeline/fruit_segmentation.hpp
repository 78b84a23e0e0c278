// Sec. IV-A, partial fruit segmentation: HSV thresholds derived from the
// hue/saturation histograms per fruit profile, connected blobs, and the
// choice of the target fruit.
//
// Candidates: among the blobs of every profile (or of the requested type
// only), pieces of one fruit that an occluder cut apart are merged (same
// depth within merge_depth_m, together no larger than the profile's
// diameter); blobs larger than a fruit or not compact are dropped. The
// target among the candidates is chosen in target_choice.hpp.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/fruit_hue_band.hpp"

namespace pushview {


struct FruitBlob {
  FruitType type = FruitType::Orange;
  cv::Mat mask;             // CV_8UC1 full image, 255 = visible fruit (M)
  cv::Rect bbox;
  double area_px = 0;
  double depth_median_m = 0;  // D_f: median depth of the segmented pixels
  HueBand band;
  double score = 0;  // area weighted by centrality, the first ranking of candidates
  // false: the type is a guess. Without a requested type the green window
  // searched is the apple's, which also holds unripe lemons and oranges.
  bool type_known = true;
};

const FruitProfile& profile_for(const FruitSegmentationConfig& cfg, FruitType t);
// The ripe-colour windows of a type: its own, and for an apple whose type
// was requested the yellow cultivars' (FruitSegmentationConfig::apple_yellow).
std::vector<const FruitProfile*> ripe_profiles(const FruitSegmentationConfig& cfg, FruitType t, bool type_requested);
// The green/yellow window of a type (green cultivars, unripe fruit).
const FruitProfile& green_profile_for(const FruitSegmentationConfig& cfg, FruitType t);

// Every fruit found (at most max_candidates, best ranked first by area
// weighted by centrality, area * exp(-r^2 / 2 sigma^2), sigma a third of the
// image diagonal). `type` restricts the search to one profile.
std::vector<FruitBlob> segment_fruit_candidates(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                                const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                                int max_candidates);

// A blob's area, box (of its mask, which holds pixels inside `box` only)
// and median depth over its pixels within the fruit depth range.
void measure_blob(FruitBlob& blob, const cv::Rect& box, const cv::Mat& depth_m, const FruitSegmentationConfig& cfg);

// The smallest and largest plausible diameters (m) over the ripe and green
// profiles of `type`, or of every type when unset.
std::pair<double, double> plausible_diameters(const FruitSegmentationConfig& cfg, std::optional<FruitType> type);

// The depth around pixel `p`: the median reading within the fruit depth range
// in a square that grows from about 2 cm at 1 m (0.02 fx px) until it holds
// five; nullopt when the image holds none.
std::optional<double> depth_near(const cv::Mat& depth_m, const Intrinsics& K, const cv::Point& p,
                                 const FruitSegmentationConfig& cfg);

// The fruits around a requested pixel `px` (image pixels): the same search
// on a window of cfg.request_window_diameters times the largest plausible
// diameter at the depth around `px` (histograms of that window only), the
// masks in full-image coordinates. The whole image when the window is 0 or
// the pixel has no depth reading near it.
std::vector<FruitBlob> segment_fruit_near(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                          const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                          const cv::Point2d& px, int max_candidates);

// The same search on the pixels of `window` only (clipped to the image;
// histograms of the window), the masks in full-image coordinates; none
// when the clipped window is under 8 pixels wide or high.
std::vector<FruitBlob> segment_fruit_in_window(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                               const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                               const cv::Rect& window, int max_candidates);

// The best-ranked candidate only.
std::optional<FruitBlob> segment_target_fruit(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                              const FruitSegmentationConfig& cfg,
                                              std::optional<FruitType> type);

}  // namespace pushview
