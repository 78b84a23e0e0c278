// Shades-of-gray white balance and value normalisation (see colour_constancy.hpp).
#include "pipeline/colour_constancy.hpp"

#include <algorithm>
#include <cmath>

namespace pushview {

ColourGains colour_constancy_gains(const cv::Mat& bgr, const cv::Mat& valid, const ColourConstancyConfig& cfg) {
  ColourGains g;
  if (bgr.empty() || bgr.type() != CV_8UC3) return g;
  // Integer counts (exact, and a frame has far fewer than 2^31 pixels); the
  // channel histograms only when the white balance needs them.
  std::array<std::array<int, 256>, 3> hist{};
  std::array<int, 256> hist_value{};
  const bool channels = cfg.white_balance;
  int count = 0;
  for (int row = 0; row < bgr.rows; ++row) {
    const cv::Vec3b* px = bgr.ptr<cv::Vec3b>(row);
    const uchar* ok = valid.empty() ? nullptr : valid.ptr<uchar>(row);
    for (int col = 0; col < bgr.cols; ++col) {
      if (ok && !ok[col]) continue;
      const cv::Vec3b c = px[col];
      if (channels) ++hist[0][c[0]], ++hist[1][c[1]], ++hist[2][c[2]];
      ++hist_value[std::max({c[0], c[1], c[2]})];
      ++count;
    }
  }
  if (count < 1) return g;
  std::array<double, 3> wb{1.0, 1.0, 1.0};
  if (channels) {
    // Shades of gray: e_c = (mean x^p)^(1/p), x in [0, 1].
    const double p = std::max(1.0, cfg.minkowski_p);
    std::array<double, 3> e{};
    for (int ch = 0; ch < 3; ++ch) {
      double sum = 0;
      for (int x = 0; x < 256; ++x) sum += hist[static_cast<size_t>(ch)][static_cast<size_t>(x)] * std::pow(x / 255.0, p);
      e[static_cast<size_t>(ch)] = std::pow(sum / count, 1.0 / p);
    }
    const double e_mean = (e[0] + e[1] + e[2]) / 3.0;
    if (e_mean > 0)
      for (size_t ch = 0; ch < 3; ++ch)
        wb[ch] = e[ch] > 0 ? std::clamp(e_mean / e[ch], 1.0 / cfg.max_gain, cfg.max_gain) : 1.0;
  }
  // Value normalisation: the percentile of V after the white balance at
  // value_target (a second pass when the white balance changed the channels).
  double scale = 1.0;
  if (cfg.value_percentile > 0) {
    if (wb[0] != 1.0 || wb[1] != 1.0 || wb[2] != 1.0) {
      hist_value.fill(0);
      for (int row = 0; row < bgr.rows; ++row) {
        const cv::Vec3b* px = bgr.ptr<cv::Vec3b>(row);
        const uchar* ok = valid.empty() ? nullptr : valid.ptr<uchar>(row);
        for (int col = 0; col < bgr.cols; ++col) {
          if (ok && !ok[col]) continue;
          const double v = std::max({px[col][0] * wb[0], px[col][1] * wb[1], px[col][2] * wb[2]});
          ++hist_value[static_cast<size_t>(std::min(255.0, v))];
        }
      }
    }
    const double want = cfg.value_percentile * count;
    long acc = 0;
    int v_pct = 255;
    for (int x = 0; x < 256; ++x) {
      acc += hist_value[static_cast<size_t>(x)];
      if (acc >= want) {
        v_pct = x;
        break;
      }
    }
    if (v_pct > 0) scale = std::clamp(cfg.value_target / v_pct, 1.0 / cfg.max_gain, cfg.max_gain);
  }
  for (size_t ch = 0; ch < 3; ++ch) g.bgr[ch] = wb[ch] * scale;
  return g;
}

cv::Mat apply_colour_gains(const cv::Mat& bgr, const ColourGains& gains) {
  cv::Mat lut(1, 256, CV_8UC3);
  for (int x = 0; x < 256; ++x)
    for (int ch = 0; ch < 3; ++ch)
      lut.at<cv::Vec3b>(0, x)[ch] = cv::saturate_cast<uchar>(x * gains.bgr[static_cast<size_t>(ch)]);
  cv::Mat out;
  cv::LUT(bgr, lut, out);
  return out;
}

cv::Mat normalise_colour(const cv::Mat& bgr, const cv::Mat& valid, const ColourConstancyConfig& cfg) {
  if (!cfg.enabled) return bgr;
  return apply_colour_gains(bgr, colour_constancy_gains(bgr, valid, cfg));
}

}  // namespace pushview
