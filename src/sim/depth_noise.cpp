// RGB-D depth simulation, D435 and Azure Kinect (see depth_noise.hpp).
#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace pushview::sim {

DepthModel d435_depth_model() { return DepthModel{}; }

DepthModel azure_kinect_depth_model() {
  DepthModel dm;
  dm.subpixel = 0.0;  // no stereo term
  dm.baseline_m = 0.032;
  dm.tof_sigma0_m = 0.0015;
  dm.tof_sigma_k = 0.0015;
  dm.min_z_m = 0.5;
  dm.max_z_m = 3.86;
  dm.fov_tan_x = std::tan(37.5 * 3.14159265358979323846 / 180.0);
  dm.fov_tan_y = std::tan(32.5 * 3.14159265358979323846 / 180.0);
  dm.fov_corner = 0.45;
  dm.edge_drop_p = 0.7;  // multipath and mixed pixels at silhouettes
  return dm;
}

DepthModel depth_model(const std::string& sensor) {
  if (sensor == "d435") return d435_depth_model();
  if (sensor == "azure_kinect") return azure_kinect_depth_model();
  throw std::invalid_argument("unknown sensor '" + sensor + "' (expected d435 or azure_kinect)");
}

double depth_sigma_m(double z, const DepthModel& dm) {
  const double stereo = dm.subpixel > 0 ? z * z * dm.subpixel / (dm.focal_px * dm.baseline_m) : 0.0;
  return stereo + dm.tof_sigma0_m + dm.tof_sigma_k * z * z;
}

namespace {

// The focal length (px) at which the discontinuity band and the fattening
// are given in pixels: the D435 colour stream at 640x480.
constexpr double kReferenceFocalPx = 615.0;

cv::Mat luminance(const cv::Mat& bgr) {
  cv::Mat lum;
  cv::cvtColor(bgr, lum, cv::COLOR_BGR2GRAY);
  lum.convertTo(lum, CV_32F, 1.0 / 255.0);
  return lum;
}

// Pixels that read nothing for reasons of the surface: too dark under the
// sensor's own light (sensor_bgr), or a glint of the daylight (lit_bgr).
// Holes come in clumps (the matcher or the pixel fails over a patch): a
// smooth random field at 1/3 resolution below the local drop probability.
cv::Mat surface_holes(const cv::Mat& lit_bgr, const cv::Mat& sensor_bgr, const DepthModel& dm, cv::RNG& rng) {
  const int H = lit_bgr.rows, W = lit_bgr.cols;
  const cv::Mat lit_lum = luminance(lit_bgr);
  const cv::Mat lum = sensor_bgr.data == lit_bgr.data ? lit_lum : luminance(sensor_bgr);
  cv::Mat glint = lit_lum > dm.glint_level;
  cv::dilate(glint, glint, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  cv::Mat coarse((H + 2) / 3 + 1, (W + 2) / 3 + 1, CV_32F), field;
  rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::resize(coarse, field, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
  cv::Mat holes(H, W, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < H; ++y) {
    const float* l = lum.ptr<float>(y);
    const uint8_t* g = glint.ptr<uint8_t>(y);
    const float* f = field.ptr<float>(y);
    uint8_t* h = holes.ptr<uint8_t>(y);
    for (int x = 0; x < W; ++x) {
      const double p = g[x] ? dm.glint_drop_p : l[x] < dm.dark_level ? dm.dark_drop_p : 0.0;
      if (p > 0 && f[x] < p) h[x] = 1;
    }
  }
  return holes;
}

// Foreground fattening (DepthModel::fatten_px): the nearest depth within
// the band, for pixels whose own surface lies clearly behind it; the rest
// keep their z. The new silhouette then drops readings as any other does.
cv::Mat fattened_z(const cv::Mat& z_m, const Intrinsics& K, const DepthModel& dm) {
  const int r = std::max(1, int(std::lround(dm.fatten_px * K.fx / kReferenceFocalPx)));
  cv::Mat far = z_m.clone();
  far.setTo(std::numeric_limits<float>::max(), z_m <= 0);
  cv::Mat nearest;
  cv::erode(far, nearest, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
  cv::Mat out = z_m.clone();
  for (int y = 0; y < z_m.rows; ++y) {
    const float* z = z_m.ptr<float>(y);
    const float* n = nearest.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < z_m.cols; ++x)
      if (z[x] > 0 && n[x] < z[x] * (1 - dm.edge_rel_jump)) o[x] = n[x];
  }
  return out;
}

}  // namespace

cv::Mat simulate_depth(const cv::Mat& z_m, const Intrinsics& K, uint32_t seed, const DepthModel& dm,
                       const cv::Mat& lit_bgr, const cv::Mat& sensor_bgr) {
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
  if (dm.fov_tan_x > 0 && dm.fov_tan_y > 0)
    for (int y = 0; y < H; ++y) {
      uint8_t* v = valid.ptr<uint8_t>(y);
      const double yn = std::abs((y - K.cy) / K.fy) / dm.fov_tan_y;
      for (int x = 0; x < W; ++x) {
        const double xn = std::abs((x - K.cx) / K.fx) / dm.fov_tan_x;
        if (xn > 1 || yn > 1 || xn + yn > 1 + dm.fov_corner) v[x] = 0;
      }
    }
  cv::RNG rng(seed ^ 0x5EEDu);
  // Stereo matching over a window correlates the error over a few pixels:
  // most of sigma comes from a field at 1/4 resolution, the rest per pixel.
  cv::Mat coarse((H + 3) / 4 + 1, (W + 3) / 4 + 1, CV_32F), field;
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 1.0);
  cv::resize(coarse, field, cv::Size(W, H), 0, 0, cv::INTER_LINEAR);
  field *= 1.6;  // bilinear upsampling of unit noise leaves sd ~0.6: restore ~1
  cv::Mat surface;
  if (!lit_bgr.empty()) {
    CV_Assert(lit_bgr.size() == z_m.size() && lit_bgr.type() == CV_8UC3);
    const cv::Mat& own = sensor_bgr.empty() ? lit_bgr : sensor_bgr;
    CV_Assert(own.size() == z_m.size() && own.type() == CV_8UC3);
    cv::RNG hole_rng(seed ^ 0x401Eu);  // own stream: the noise above stays as without holes
    surface = surface_holes(lit_bgr, own, dm, hole_rng);
  }
  // The discontinuity band scales with the resolution (one pixel at 615 px).
  const int er = std::max(1, int(std::lround(K.fx / kReferenceFocalPx)));
  const cv::Mat fat = dm.fatten_px > 0 ? fattened_z(z_m, K, dm) : cv::Mat();
  const cv::Mat& z_seen = fat.empty() ? z_m : fat;  // the surface the matcher reports
  cv::RNG mix_rng(seed ^ 0x313Du);  // own stream: without mixed pixels nothing changes
  cv::Mat out(H, W, CV_16UC1, cv::Scalar(0));
  for (int y = 0; y < H; ++y) {
    const float* z = z_seen.ptr<float>(y);
    const uint8_t* v = valid.ptr<uint8_t>(y);
    const uint8_t* sh = surface.empty() ? nullptr : surface.ptr<uint8_t>(y);
    uint16_t* o = out.ptr<uint16_t>(y);
    for (int x = 0; x < W; ++x) {
      const double zt = z[x];
      if (zt <= 0 || !v[x] || zt < dm.min_z_m || zt > dm.max_z_m) continue;
      bool edge = false;
      float z_other = 0;  // the first neighbour across the discontinuity (0: none there)
      for (int dy = -er; dy <= er && !edge; ++dy)
        for (int dx = -er; dx <= er; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= H || xx < 0 || xx >= W) continue;
          const float zn = z_seen.at<float>(yy, xx);
          if (zn <= 0 || std::abs(zn - zt) > dm.edge_rel_jump * zt) { edge = true, z_other = zn; break; }
        }
      if (edge && rng.uniform(0.0, 1.0) < dm.edge_drop_p) continue;
      if (sh && sh[x]) continue;
      double z_read = zt;
      if (edge && dm.mixed_p > 0 && z_other > 0 && mix_rng.uniform(0.0, 1.0) < dm.mixed_p)
        z_read = zt + mix_rng.uniform(0.0, 1.0) * (z_other - zt);
      const double sd = depth_sigma_m(z_read, dm);
      const double zn = z_read + sd * (0.9 * field.at<float>(y, x) + 0.44 * rng.gaussian(1.0));
      const double q = std::round(zn / K.depth_scale_m);
      o[x] = uint16_t(std::clamp(q, 0.0, 65535.0));
    }
  }
  return out;
}

}  // namespace pushview::sim
