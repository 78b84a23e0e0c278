// Single fruits out of a cluster (Sec. IV-A produces one blob per connected
// fruit-coloured region; touching fruits form one region): the blob is cut
// along depth discontinuities between neighbours, markers are the maxima of
// its distance transform at least a core radius deep (relative to the
// expected fruit radius at its depth), a watershed on the distance map
// gives one region per marker, and neighbouring regions whose neck is wide
// and whose depths agree are merged back (one fruit, not two). See
// docs/method.md, "Touching fruit".
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "pipeline/config.hpp"

namespace pushview {

// `mask` CV_8UC1 0/255 and `depth_m` CV_32FC1 (0 = no reading) of the same
// size. expected_diameter_px: the profile's diameter at the blob's depth;
// radius_m: half the profile's diameter. Returns one mask per fruit (same
// size as `mask`, 0/255), largest first; a single fruit gives one mask equal
// to `mask`.
std::vector<cv::Mat> split_touching_fruit(const cv::Mat& mask, const cv::Mat& depth_m, double expected_diameter_px,
                                          double radius_m, const FruitSplitConfig& cfg);

// Pixels of `mask` whose depth steps by more than max(step_m, noise_per_m2
// z^2) to a 4-neighbour (both with a reading), the farther side marked: the
// outline between things at different depths. The z^2 term keeps a
// stereo sensor's noise, which grows with the square of the depth, from
// cutting a far fruit's own surface.
cv::Mat depth_edge_mask(const cv::Mat& mask, const cv::Mat& depth_m, double step_m, double noise_per_m2 = 0);

// The markers' test: pixels of `map` (CV_32FC1) at least min_value that no
// pixel of the window `kernel` (CV_8UC1, odd-sized, centred) exceeds, as
// 0/255; the same as (map >= dilate(map, kernel)) & (map >= min_value),
// without dilating the whole map.
cv::Mat window_maxima(const cv::Mat& map, const cv::Mat& kernel, float min_value);

}  // namespace pushview
