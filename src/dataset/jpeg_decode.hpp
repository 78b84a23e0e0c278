// JPEG decoding of untrusted bytes with libjpeg(-turbo) directly, so that
// its warnings ("Corrupt JPEG data: N extraneous bytes ...") never reach
// stderr: OpenCV's decoder keeps libjpeg's default message handler.
#pragma once

#include <cstddef>
#include <string>

#include <opencv2/core.hpp>

namespace pushview {

// Decodes a baseline or progressive JPEG to CV_8UC3 (BGR) or CV_8UC1
// (greyscale). Returns false with `error` set when libjpeg fails or the
// image is CMYK/YCCK; warnings are dropped, as the image still decodes.
bool jpeg_decode(const unsigned char* data, std::size_t size, cv::Mat& out, std::string& error);

}  // namespace pushview
