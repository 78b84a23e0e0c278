// Procedural textures (see textures.hpp): value noise made by upsampling
// random grids, combined per material.
#include "sim/textures.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace pushview::sim {
namespace {

// Smooth noise in [0,1] of size rows x cols with about `cells` features across.
cv::Mat value_noise(cv::RNG& rng, int rows, int cols, int cells_y, int cells_x) {
  cv::Mat g(std::max(2, cells_y), std::max(2, cells_x), CV_32F);
  rng.fill(g, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat out;
  cv::resize(g, out, cv::Size(cols, rows), 0, 0, cv::INTER_CUBIC);
  return out;
}

cv::Mat to_bgr8(const cv::Mat& r, const cv::Mat& g, const cv::Mat& b) {
  std::vector<cv::Mat> ch{b, g, r};
  cv::Mat f, out;
  cv::merge(ch, f);
  f.convertTo(out, CV_8UC3, 255.0);
  return out;
}

}  // namespace

cv::Mat bark_texture(uint32_t seed) {
  cv::RNG rng(seed | 1u);
  const int H = 256, W = 64;  // rows along the branch, columns around it
  cv::Mat fiss = value_noise(rng, H, W, 12, 24);    // elongated along the branch
  cv::Mat blot = value_noise(rng, H, W, 24, 8);
  cv::Mat fine(H, W, CV_32F);
  rng.fill(fine, cv::RNG::NORMAL, 0.0, 0.05);
  cv::Mat m = 0.55 + 0.35 * fiss + 0.15 * blot + fine;
  // dark fissures where the elongated noise is low
  cv::Mat dark;
  cv::threshold(fiss, dark, 0.25, 1.0, cv::THRESH_BINARY_INV);
  m -= 0.25 * dark;
  cv::GaussianBlur(m, m, cv::Size(3, 3), 0.6);
  cv::Mat r = m * 1.0, g = m * 0.98, b = m * 0.95;
  return to_bgr8(cv::min(r, 1.0), cv::min(g, 1.0), cv::min(b, 1.0));
}

cv::Mat fruit_texture(const std::string& type, const Eigen::Vector3d& c1, const Eigen::Vector3d& c2,
                      uint32_t seed) {
  cv::RNG rng(seed | 1u);
  const int H = 128, W = 256;
  cv::Mat low = value_noise(rng, H, W, 4, 8);
  cv::Mat mid = value_noise(rng, H, W, 16, 32);
  cv::Mat pores(H, W, CV_32F);
  rng.fill(pores, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(pores, pores, cv::Size(3, 3), 0.7);
  cv::Mat mix(H, W, CV_32F), shade(H, W, CV_32F, cv::Scalar(1.0));
  for (int y = 0; y < H; ++y) {
    const double lat = (y + 0.5) / H;  // 0 stem pole .. 1 calyx pole
    const double pole = std::pow(std::abs(2 * lat - 1), 6.0);
    for (int x = 0; x < W; ++x) {
      double a = 0;  // share of the second colour
      const float l = low.at<float>(y, x), md = mid.at<float>(y, x);
      if (type == "apple") {
        // blush: the over-colour covers a random side; streaks along the meridians
        const double side = 0.5 + 0.5 * std::cos(6.2832 * (x + 0.5) / W + 9.0 * l);
        const double streak = 0.5 + 0.5 * std::sin(x * 0.9 + 6.0 * md);
        a = std::clamp(1.15 - 1.3 * side - 0.15 * streak + 0.4 * (l - 0.5), 0.0, 1.0);
        shade.at<float>(y, x) = float(1.0 - 0.25 * pole);
      } else if (type == "lemon") {
        a = std::clamp(pole * 1.5 + 0.5 * (l - 0.6), 0.0, 1.0);
        shade.at<float>(y, x) = float(1.0 + 0.06 * pores.at<float>(y, x) - 0.05 * md);
      } else {  // orange
        a = std::clamp(0.5 * (l - 0.3) + 0.3 * pole, 0.0, 1.0);
        shade.at<float>(y, x) = float(1.0 + 0.07 * pores.at<float>(y, x) - 0.06 * md);
      }
      mix.at<float>(y, x) = float(a);
    }
  }
  cv::Mat ch[3];
  for (int k = 0; k < 3; ++k) {
    ch[k] = ((1.0 - mix) * c1[k] + mix * c2[k]);
    ch[k] = ch[k].mul(shade);
  }
  if (type == "apple") {  // lenticels: sparse light dots
    for (int i = 0; i < 260; ++i) {
      const int x = rng.uniform(0, W), y = rng.uniform(4, H - 4);
      for (int k = 0; k < 3; ++k) ch[k].at<float>(y, x) = std::min(1.0f, ch[k].at<float>(y, x) * 1.5f + 0.08f);
    }
  }
  for (auto& m : ch) m = cv::min(cv::max(m, 0.0), 1.0);
  return to_bgr8(ch[0], ch[1], ch[2]);
}

cv::Mat foliage_texture(uint32_t seed) {
  cv::RNG rng(seed | 1u);
  const int S = 256;
  cv::Mat a = value_noise(rng, S, S, 26, 26), b = value_noise(rng, S, S, 6, 6);
  cv::Mat m = 0.5 + 0.5 * a.mul(0.6 + 0.8 * b);
  cv::Mat shadow = (1.0 - a).mul(1.0 - a);  // soft dark hollows between leaf masses
  m -= 0.25 * shadow;
  m = cv::min(cv::max(m, 0.05), 1.0);
  cv::Mat hue = value_noise(rng, S, S, 8, 8);
  cv::Mat r = m.mul(0.8 + 0.4 * hue), g = m, bl = m.mul(0.85 + 0.2 * (1 - hue));
  return to_bgr8(cv::min(r, 1.0), g, cv::min(bl, 1.0));
}

cv::Mat ground_texture(const Eigen::Vector3d& rgb, uint32_t seed) {
  cv::RNG rng(seed | 1u);
  const int S = 256;
  cv::Mat grass = value_noise(rng, S, S, 8, 8), fine = value_noise(rng, S, S, 64, 64);
  cv::Mat ch[3];
  const double grass_rgb[3] = {0.22, 0.32, 0.12};
  for (int k = 0; k < 3; ++k) {
    cv::Mat g = grass;
    ch[k] = (1.0 - g) * rgb[k] + g * grass_rgb[k];
    ch[k] = ch[k].mul(0.7 + 0.5 * fine);
    ch[k] = cv::min(ch[k], 1.0);
  }
  return to_bgr8(ch[0], ch[1], ch[2]);
}

}  // namespace pushview::sim
