// Write a whole file so that readers never see half of it: write a
// temporary file beside the target, then rename it over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pushview {

// Throws InputError(path, problem) when the file cannot be written.
void write_file_atomic(const std::string& path, const std::string& bytes);
// The same for a file made as it is written: `write` fills the temporary
// file's stream, which is renamed over `path` when all of it is on disk.
void write_stream_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
// Encodes by the extension (.png, .jpg) with OpenCV, then writes atomically.
// `params` go to cv::imencode (e.g. the PNG compression level).
void write_image_atomic(const std::string& path, const cv::Mat& image, const std::vector<int>& params = {});

}  // namespace pushview
