// Sec. V-B: 2D Hough segments on the binary branch image, and the removal
// of similar lines by their Hough parameters (rho, theta) with thresholds
// rho_th and theta_th (paper: 25 px and pi/6).
// The segments are found on the medial ridge of the branch image (local
// maxima of its distance transform) at half resolution, so that a thick
// branch gives segments along its axis rather than across its width.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/config.hpp"
#include "pipeline/result.hpp"

namespace pushview {

struct BranchSegment2D {
  Segment2D seg;
  double radius_px = 0.0;  // half the branch width along the segment
};

// Hough normal form of the infinite line through a segment: theta in
// [0, pi), rho signed (px).
void hough_params(const Segment2D& s, double* rho, double* theta);

// Merges segments whose (rho, theta) are both within the thresholds: the
// longer one is kept, extended to cover the other's extent along it. With
// touch_tol_px >= 0, only segments whose strips touch (the shorter's mean
// distance from the longer's line at most their radii plus touch_tol_px):
// two thin branches side by side, within rho_th of each other, both stay.
std::vector<BranchSegment2D> remove_similar_lines(std::vector<BranchSegment2D> segs, double rho_th, double theta_th,
                                                  double touch_tol_px = -1.0);

std::vector<BranchSegment2D> detect_segments_2d(const cv::Mat& branch_mask, const Hough2DConfig& cfg);

}  // namespace pushview
