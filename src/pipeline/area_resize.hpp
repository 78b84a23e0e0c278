// Area averaging of an 8-bit image to a smaller size: each output pixel is
// the mean of the input it covers, the weights of cv::INTER_AREA. For the
// frame at the branch stages' working resolution (working_resolution.hpp;
// docs/method.md, "Branches at a working resolution"): at a non-integer
// scale OpenCV's INTER_AREA runs a generic loop per output pixel (10 ms for
// a 1920x1080 colour frame on one core); two separable passes, the rows as
// whole vectorisable rows first, give the same means in a third of that.
#pragma once

#include <opencv2/core.hpp>

namespace pushview {

// `src` (CV_8UC1 or CV_8UC3) averaged to `size`, no larger than src in
// either direction; each value within 1 of cv::resize(..., INTER_AREA).
// Throws std::invalid_argument otherwise.
cv::Mat area_downsample(const cv::Mat& src, cv::Size size);

}  // namespace pushview
