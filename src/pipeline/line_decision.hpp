// Algorithm 2 (Sec. VI-A), the pushing-line decision: keep the 3D segments
// within d_V of the view frustum whose nearest part is in front of the fruit
// centre (z < z_c); project each with m^-1; take the one most perpendicular
// to O_f: gamma = |alpha - pi/2|, alpha = arccos(|l_2D . O_f|) (the printed
// gamma = alpha - pi/2 needs the absolute value, docs/method.md).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

// |alpha - pi/2| for the projected segment against the unit image vector o_f.
double perpendicularity_gap(const Segment3D& s, const Eigen::Vector2d& o_f, const Intrinsics& K);

// Evidence that a branch hides the fruit (target choice, docs/method.md):
// the longest run, in pixels, of a line's projection over the fruit's hidden
// part M-bar' (mask_full without mask_visible) in front of the fruit centre,
// over the lines that cross the hidden part more than the visible one (a
// line over the visible fruit lies behind it, or is no branch).
int hidden_pixels_crossed(const std::vector<Segment3D>& lines, const FruitEstimate& fruit, const Intrinsics& K);

// Marks near_view on every segment and returns the index of the pushing
// line, or -1 when no segment is near the view.
int decide_push_line(std::vector<Segment3D>& lines, const ViewFrustum& V, const Eigen::Vector2d& o_f,
                     const Intrinsics& K, const LineDecisionConfig& cfg);

}  // namespace pushview
