// The target rule of docs/method.md, "Target choice" (the paper takes the
// one fruit in view): without a named pixel the candidates are ranked by
// their quick completion (steps 3 and 4) and by the branch lines that cross
// their hidden part (step 5); with one (cfg.target_px), the fruit at that
// pixel ("A fruit found at the named pixel").
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/pipeline.hpp"

namespace pushview {

// Target rule (docs/method.md, "Target choice"), steps 3 and 4: the camera
// is pointed at the fruit of interest and the method is for occluded fruit,
// so the score of a candidate is its completed area, weighted by the
// centrality of its completed centre, by occluded_weight when the geometric
// completion finds it occluded (r_o), and by border_weight when its
// completion reaches the image border (a fruit cut by the frame is not the
// one aimed at), and by centre_weight when its visible part holds the
// image centre pixel (the camera, or a crop, is aimed at it) and colour
// found it: the first colour_found candidates (the depth sphere at the
// centre holds it by construction, and on a noisy far surface may be none).
// target.occluded_first restores the strict rule: occluded candidates first.
struct RankedCandidate {
  const FruitBlob* blob = nullptr;
  FruitEstimate quick;  // the geometric (ellipse) analysis
  double score = 0;
  bool at_border = false, holds_centre = false, branch_crossed = false;  // the weights applied
};

// The ranking as the result reports it (PipelineResult::candidates), the
// chosen blob flagged.
std::vector<CandidateScore> candidate_scores(const std::vector<RankedCandidate>& ranked, const FruitBlob* chosen);

// Each candidate with its quick (ellipse) analysis and its score; the first
// colour_found of them came from a colour search.
std::vector<RankedCandidate> rank_candidates(const std::vector<FruitBlob>& candidates, const Frame& f,
                                             const PipelineConfig& cfg, size_t colour_found);

// The highest score; with occluded_first, an occluded candidate before any
// unoccluded one.
const RankedCandidate* best_ranked(const std::vector<RankedCandidate>& ranked, bool occluded_first);

// Step 5: the method is for fruit a branch hides, so an occluded candidate
// whose hidden part one of the frame's lines crosses in front of it
// (hidden_pixels_crossed) over branch_min_cross_diameters of its completed
// size has its score weighted by branch_weight.
void weight_by_branches(std::vector<RankedCandidate>& ranked, const std::vector<Segment3D>& lines,
                        const Intrinsics& K, const TargetChoiceConfig& tc);

// The fruit at cfg.target_px (set): the frame's candidate that holds it,
// then the searches around the pixel in the order of docs/method.md ("A
// fruit found at the named pixel"), then the searches without depth, pale
// and dark. `candidates` becomes the search the target comes from; nullptr
// when no fruit is there.
const FruitBlob* requested_fruit(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                 const PipelineConfig& cfg, std::optional<FruitType> type, int max_candidates);

}  // namespace pushview
