// Sec. IV-A's search for the visible fruit, with the searches around it of
// docs/method.md ("Target choice", "Fruit without depth", "Pale fruit",
// "Dark frames"): the frame's candidates, then the central window's, a fruit
// without depth at the image centre and the depth sphere there; when none is
// found, the search without depth, the pale and the dark searches.
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"

namespace pushview {

inline constexpr int kMaxRequestCandidates = 64;  // fruits searched for a requested target pixel

struct FruitCandidates {
  std::vector<FruitBlob> blobs;
  size_t colour_found = 0;  // the first colour_found blobs came from a colour search (not the depth sphere)
};

// Every candidate of the frame, in the order above. With a named pixel
// (cfg.target_px) only the frame's search runs: the searches at the pixel
// are the target choice's (target_choice.hpp, requested_fruit).
FruitCandidates find_fruit_candidates(const cv::Mat& hsv, const Frame& f, const PipelineConfig& cfg,
                                      std::optional<FruitType> type, int max_candidates);

// Whether the last search for a fruit runs (pale fruit, docs/method.md).
bool pale_search(const FruitSegmentationConfig& fruit);
// Every profile's saturation floor times fruit.pale_sat_floor_scale.
FruitSegmentationConfig pale_config(const FruitSegmentationConfig& fruit);
// The dark search (fruit.dark_search, docs/method.md "Dark frames"): in an
// underexposed frame fruit falls under the profiles' value floors, which a
// gain would lift it over with its hue unchanged. The floors' scale is one
// over the brightening gain of the value normalisation (colour_constancy's
// value_percentile, value_target, max_gain), or 0 when it would not
// brighten the frame (no such search).
double dark_floor_scale(const Frame& f, const PipelineConfig& cfg);
// Every profile's value floor times `scale`.
FruitSegmentationConfig dark_config(const FruitSegmentationConfig& fruit, double scale);
// Sec. IV-A again when the search with depth finds nothing: ripe-coloured
// blobs without any depth reading, at the depth their size gives
// (fruit.depthless_fallback).
std::vector<FruitBlob> segment_fruit_without_depth(const cv::Mat& hsv, const Frame& f, const PipelineConfig& cfg,
                                                   std::optional<FruitType> type, int max_candidates);

}  // namespace pushview
