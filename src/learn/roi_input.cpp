// Sec. IV-B: the masked, ROI-normalised depth input D_M' of the U-Net (see
// roi_input.hpp for the normalisation and resizing rules).
#include "learn/roi_input.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace pushview::learn {

namespace {

float percentile(std::vector<float>& v, double q) {
  const size_t k = static_cast<size_t>(std::lround(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

bool make_net_input(const cv::Mat& visible_mask, const cv::Mat& depth_m, cv::Mat* out,
                    int side) {
  *out = cv::Mat::zeros(side, side, CV_32FC1);
  if (visible_mask.empty() || visible_mask.type() != CV_8UC1) return false;
  const bool have_depth = !depth_m.empty() && depth_m.type() == CV_32FC1 &&
                          depth_m.size() == visible_mask.size();
  std::vector<float> z;
  int visible = 0;
  for (int r = 0; r < visible_mask.rows; ++r) {
    const uchar* m = visible_mask.ptr<uchar>(r);
    const float* d = have_depth ? depth_m.ptr<float>(r) : nullptr;
    for (int c = 0; c < visible_mask.cols; ++c) {
      if (!m[c]) continue;
      ++visible;
      if (d && std::isfinite(d[c]) && d[c] > 0.f) z.push_back(d[c]);
    }
  }
  if (visible < kMinVisiblePixels) return false;

  float z_lo = 0, z_hi = 0, z_med = 0;
  const bool ranged = z.size() >= 3;
  if (ranged) {
    z_med = percentile(z, 0.5);
    z_lo = percentile(z, 0.02);
    z_hi = percentile(z, 0.98);
  }
  const float span = z_hi - z_lo;
  auto norm = [&](float zz) {
    if (!ranged || span < 1e-3f) return 1.0f;
    const float t = std::clamp((z_hi - zz) / span, 0.0f, 1.0f);
    return kNormEps + (1.0f - kNormEps) * t;
  };
  const float v_missing = norm(z_med);

  cv::Mat value(visible_mask.size(), CV_32FC1, cv::Scalar(0));
  cv::Mat cover(visible_mask.size(), CV_32FC1, cv::Scalar(0));
  for (int r = 0; r < visible_mask.rows; ++r) {
    const uchar* m = visible_mask.ptr<uchar>(r);
    const float* d = have_depth ? depth_m.ptr<float>(r) : nullptr;
    float* v = value.ptr<float>(r);
    float* cv_ = cover.ptr<float>(r);
    for (int c = 0; c < visible_mask.cols; ++c) {
      if (!m[c]) continue;
      cv_[c] = 1.f;
      v[c] = (d && std::isfinite(d[c]) && d[c] > 0.f) ? norm(d[c]) : v_missing;
    }
  }
  if (value.rows != side || value.cols != side) {
    cv::Mat v56, c56;
    cv::resize(value, v56, cv::Size(side, side), 0, 0, cv::INTER_AREA);
    cv::resize(cover, c56, cv::Size(side, side), 0, 0, cv::INTER_AREA);
    int n = 0;
    for (int r = 0; r < side; ++r) {
      const float* vv = v56.ptr<float>(r);
      const float* cc = c56.ptr<float>(r);
      float* o = out->ptr<float>(r);
      for (int c = 0; c < side; ++c) {
        if (cc[c] > 0.5f) {
          o[c] = std::clamp(vv[c] / cc[c], kNormEps, 1.0f);
          ++n;
        }
      }
    }
    if (n < kMinVisiblePixels) {
      out->setTo(0);
      return false;
    }
  } else {
    value.copyTo(*out);
  }
  return true;
}

cv::Mat resize_mask(const cv::Mat& mask_u8, int side) {
  if (mask_u8.rows == side && mask_u8.cols == side) return mask_u8 > 0;
  cv::Mat f, f56;
  mask_u8.convertTo(f, CV_32F, 1.0 / 255.0);
  cv::resize(f, f56, cv::Size(side, side), 0, 0, cv::INTER_AREA);
  return f56 > 0.5f;
}

}  // namespace pushview::learn
