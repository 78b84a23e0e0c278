// Lines across a branch (docs/method.md, "Lines across a branch"; after
// Algorithm 1 of Sec. V-B or the RANSAC baseline, not in the paper): a 3D
// line that lies, over most of its length, within a branch's width of a
// longer line but runs in another direction crosses that branch (its
// width, a leaf stalk on it, a fork's first centimetres); it is no branch
// of its own. See LineCrossingConfig.
#pragma once

#include <vector>

#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

// Share of `line`'s samples (every cfg.sample_step_m, both ends included)
// within cfg.band_m of the segment `other`, in [0, 1]. Both in metres, in
// one frame.
double share_within_band(const Segment3D& line, const Segment3D& other, const LineCrossingConfig& cfg);

// The lines, in their order, without those that cross a longer kept line:
// at least cfg.min_share of their samples within cfg.band_m of it, their
// directions more than cfg.min_angle_rad apart. Longest first, so a line
// dropped never drops another. All of them when disabled. The dropped ones,
// each with the line it crosses, are appended to `dropped` when given.
std::vector<Segment3D> drop_lines_across_branches(const std::vector<Segment3D>& lines, const LineCrossingConfig& cfg,
                                                  std::vector<DroppedLine>* dropped = nullptr);

}  // namespace pushview
