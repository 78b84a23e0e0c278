// D435 depth simulation (see depth_noise.hpp).
#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace pushview::sim {

double depth_sigma_m(double z, const DepthModel& dm) {
  return z * z * dm.subpixel / (dm.focal_px * dm.baseline_m);
}

cv::Mat simulate_depth(const cv::Mat& z_m, const Intrinsics& K, uint32_t seed, const DepthModel& dm) {
  const int H = z_m.rows, W = z_m.cols;
  cv::Mat valid(H, W, CV_8UC1, cv::Scalar(1));
  // Invalid band: a far pixel p is hidden from the second imager when a
  // nearer pixel q to its right has a disparity exceeding their distance.
  const double fb = K.fx * dm.baseline_m;  // disparity in colour pixels = fb / z
  std::vector<double> disp(W);
  for (int y = 0; y < H; ++y) {
    const float* z = z_m.ptr<float>(y);
    for (int x = 0; x < W; ++x) disp[x] = z[x] > 0 ? fb / z[x] : 0.0;
    uint8_t* v = valid.ptr<uint8_t>(y);
    double run_max = -1e9;  // max over q > x of disp[q] - q
    for (int x = W - 1; x >= 0; --x) {
      if (z[x] > 0 && run_max + x > disp[x] + 0.5) v[x] = 0;  // some disp[q] - (q - x) > disp[x]
      run_max = std::max(run_max, disp[x] - x);
    }
  }
  cv::RNG rng(seed ^ 0x5EEDu);
  // Stereo matching over a window correlates the error over a few pixels:
  // most of sigma comes from a field at 1/4 resolution, the rest per pixel.
  cv::Mat coarse((H + 3) / 4 + 1, (W + 3) / 4 + 1, CV_32F), field;
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
  cv::resize(coarse, field, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
  field *= 1.6;  // bilinear upsampling of unit noise leaves sd ~0.6: restore ~1
  cv::Mat out(H, W, CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < H; ++y) {
    const float* z = z_m.ptr<float>(y);
    const uint8_t* v = valid.ptr<uint8_t>(y);
    uint16_t* o = out.ptr<uint16_t>(y);
    for (int x = 0; x < W; ++x) {
      const double zt = z[x];
      if (zt <= 0 || !v[x] || zt < dm.min_z_m || zt > dm.max_z_m) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= H || xx < 0 || xx >= W) continue;
          const float zn = z_m.at<float>(yy, xx);
          if (zn <= 0 || std::abs(zn - zt) > dm.edge_rel_jump * zt) { edge = true; break; }
        }
      if (edge && rng.uniform(0.0, 1.0) < dm.edge_drop_p) continue;
      const double sd = depth_sigma_m(zt, dm);
      const double zn = zt + sd * (0.9 * field.at<float>(y, x) + 0.44 * rng.gaussian(1.0));
      const double q = std::round(zn / K.depth_scale_m);
      o[x] = uint16_t(std::clamp(q, 0.0, 65535.0));
    }
  }
  return out;
}

}  // namespace pushview::sim
