#include "dataset/atomic_write.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "core/input_error.hpp"

namespace pushview {

void write_file_atomic(const std::string& path, const std::string& bytes) {
  write_stream_atomic(path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void write_stream_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, "cannot write the file (directory missing or not writable)");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path, "cannot rename the temporary file into place: " + ec.message());
  }
}

void write_image_atomic(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? ".png" : path.substr(dot);
  std::vector<uchar> buf;
  if (image.empty() || !cv::imencode(ext, image, buf, params))
    throw InputError(path, "cannot encode the image");
  write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace pushview
