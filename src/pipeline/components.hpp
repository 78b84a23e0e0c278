// Connected components of a binary mask with each one's area and box: the
// blob step of Sec. IV-A (one blob per connected fruit-coloured region) and
// the branch-shape filter of docs/method.md, "Branch depth ridges".
//
// cv::connectedComponents labels, and one pass over its labels counts the
// area and the box: in OpenCV 4.6 cv::connectedComponentsWithStats spends
// five times the labelling on its statistics (a 640x480 ridge mask: 2.3 ms
// against 0.4 ms). The labels are the same as that function's, since both
// run the same labelling.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace pushview {

struct ComponentStats {
  int area = 0;  // pixels
  cv::Rect box;  // tight bounding box, in the mask's pixels
};

struct Components {
  cv::Mat labels;                    // CV_32SC1, 0 = background, 1..n-1 the components
  std::vector<ComponentStats> stats;  // one per label; stats[0], the background, has its area only
  int count() const { return static_cast<int>(stats.size()); }
};

// `mask` CV_8UC1, non-zero = foreground; 8-connectivity.
Components connected_components(const cv::Mat& mask);

// The pixels (255) of mask's 8-connected components that hold a non-zero
// pixel of seed (of mask's size): the pieces a seed reaches.
cv::Mat components_touching(const cv::Mat& mask, const cv::Mat& seed);

// Each pixel's distance (pixels, cv::DIST_L2 with the 3x3 mask) to the
// nearest zero of `mask_box` (CV_8UC1, a piece's box), the box's edge
// counting as zero: CV_32FC1 of its size.
cv::Mat distance_inside(const cv::Mat& mask_box);

// The largest disc inscribed in the pixels of `mask_box`, as
// distance_inside gives it: its centre (in mask_box's pixels; the first
// maximum in row order) and radius. Radius 0 for an empty mask.
struct InscribedDisc {
  cv::Point centre;
  double radius_px = 0;
};
InscribedDisc largest_inscribed_disc(const cv::Mat& mask_box);

}  // namespace pushview
