// Depth-ridge branch pixels beside the colour rule of Sec. V-B (see
// branch_depth.hpp; docs/method.md, "Branch depth ridges").
#include "pipeline/branch_depth.hpp"
#include "pipeline/components.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace pushview {

cv::Mat depth_for_branches(const cv::Mat& depth_m, const BranchDepthConfig& cfg) {
  if (!cfg.median_filter) return depth_m;
  cv::Mat out;  // a new image: the caller's depth stays as read
  cv::medianBlur(depth_m, out, 5);
  return out;
}

cv::Mat depth_ridges(const cv::Mat& depth_raw_m, const Intrinsics& K, double max_depth_m, const BranchDepthConfig& cfg) {
  cv::Mat out = cv::Mat::zeros(depth_raw_m.size(), CV_8UC1);
  // A 5x5 median first: single-pixel depth noise on a far surface would
  // otherwise pass the two-sided test by chance.
  const cv::Mat depth_m = depth_for_branches(depth_raw_m, cfg);
  const double f = 0.5 * (K.fx + K.fy);
  const float zmax = static_cast<float>(max_depth_m);
  // Offsets times f, so that the step in pixels is one division per pixel.
  const double offsets_f[2] = {cfg.offset_near_m * f, cfg.offset_far_m * f};
  const int rows = depth_m.rows, cols = depth_m.cols;
  // A side is "behind" when deeper by the margin, or (holes_are_far) without
  // a reading; a side outside the image is unknown and fails.
  const bool holes_far = cfg.holes_are_far;
  const float* z0 = depth_m.ptr<float>(0);
  const size_t stride = depth_m.step1();
  auto behind = [&](int r, int c, float z, float margin) {
    // One unsigned compare per axis: a negative index wraps past the size.
    if (static_cast<unsigned>(r) >= static_cast<unsigned>(rows) ||
        static_cast<unsigned>(c) >= static_cast<unsigned>(cols))
      return false;
    const float zs = z0[static_cast<size_t>(r) * stride + static_cast<size_t>(c)];
    return zs <= 0 ? holes_far : zs > z + margin;
  };
  for (int r = 0; r < rows; ++r) {
    const float* z = depth_m.ptr<float>(r);
    uchar* o = out.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) {
      const float zc = z[c];
      if (!(zc > 0) || zc >= zmax) continue;
      // The margin grows with the depth noise of a stereo camera (~z^2).
      const float margin = static_cast<float>(cfg.margin_m + cfg.margin_per_m2 * double(zc) * zc);
      bool ridge = false;
      for (int s = 0; s < 2 && !ridge; ++s) {
        if (offsets_f[s] <= 0) continue;
        const double d_px = std::max(1.5, offsets_f[s] / zc);
        // Four directions of unit length: horizontal, vertical and the two
        // diagonals, as (column, row) steps; two roundings serve all four.
        // Both lengths are at least 1, where x + 0.5 truncated rounds as
        // lround does (half away from zero), without the library call.
        const int a = static_cast<int>(d_px + 0.5), b = static_cast<int>(d_px * M_SQRT1_2 + 0.5);
        const int steps[4][2] = {{a, 0}, {0, a}, {b, b}, {b, -b}};
        for (int k = 0; k < 4 && !ridge; ++k) {
          const int dc = steps[k][0], dr = steps[k][1];
          ridge = behind(r + dr, c + dc, zc, margin) && behind(r - dr, c - dc, zc, margin);
        }
      }
      if (ridge) o[c] = 255;
    }
  }
  return out;
}

void remove_wide_parts(cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K, double max_width_m) {
  // Seeds: pixels whose inscribed radius (distance transform) reaches half
  // max_width_m at their own depth; the wide part is the union of their
  // inscribed discs (an opening by a metric disc), so a fruit or a leaf
  // touching a branch goes and the branch beside it stays.
  cv::Mat dist_px;
  cv::distanceTransform(mask, dist_px, cv::DIST_L2, 3);
  const double f = 0.5 * (K.fx + K.fy);
  cv::Mat wide = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (int r = 0; r < mask.rows; ++r) {
    const float* d = dist_px.ptr<float>(r);
    const float* z = depth_m.ptr<float>(r);
    for (int c = 0; c < mask.cols; ++c) {
      if (!(d[c] > 0) || !(z[c] > 0)) continue;
      const double radius_px = 0.5 * max_width_m * f / z[c];
      if (d[c] >= radius_px) cv::circle(wide, cv::Point(c, r), static_cast<int>(std::lround(d[c])), cv::Scalar(255), cv::FILLED);
    }
  }
  mask.setTo(0, wide);
}

void keep_branch_shaped(cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K, const BranchDepthConfig& cfg) {
  remove_wide_parts(mask, depth_m, K, cfg.max_width_m);
  const Components comps = connected_components(mask);
  const cv::Mat& labels = comps.labels;
  const int n = comps.count();
  if (n <= 1) return;
  // Width of a piece: twice its largest inscribed radius (distance
  // transform), so a disc is as wide as it is long; length: area over
  // width. Both in metres at the piece's mean depth.
  cv::Mat dist_px;
  cv::distanceTransform(mask, dist_px, cv::DIST_L2, 3);
  std::vector<double> max_dist(static_cast<size_t>(n), 0.0), z_sum(static_cast<size_t>(n), 0.0);
  std::vector<int> z_count(static_cast<size_t>(n), 0);
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const float* d = dist_px.ptr<float>(r);
    const float* z = depth_m.ptr<float>(r);
    for (int c = 0; c < mask.cols; ++c) {
      const size_t k = static_cast<size_t>(l[c]);
      if (k == 0) continue;
      max_dist[k] = std::max(max_dist[k], double(d[c]));
      if (z[c] > 0) z_sum[k] += z[c], ++z_count[k];
    }
  }
  const double f = 0.5 * (K.fx + K.fy);
  std::vector<uchar> keep(static_cast<size_t>(n), 0);
  for (int i = 1; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (z_count[k] == 0) continue;
    const double area = comps.stats[k].area;
    const double z = z_sum[k] / z_count[k];
    const double width_px = std::max(1.0, 2.0 * max_dist[k]);
    const double length_px = area / width_px;
    keep[k] = length_px >= cfg.min_elongation * width_px && length_px * z / f >= cfg.min_length_m;
  }
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    uchar* m = mask.ptr<uchar>(r);
    for (int c = 0; c < mask.cols; ++c)
      if (l[c] && !keep[static_cast<size_t>(l[c])]) m[c] = 0;
  }
}

cv::Mat branch_pixels_from_depth(const cv::Mat& depth_m, const cv::Mat& hsv, const cv::Mat& fruit_mask,
                                 const Intrinsics& K, double max_depth_m, const BranchSegmentationConfig& colour,
                                 const BranchDepthConfig& cfg) {
  cv::Mat ridge = depth_ridges(depth_m, K, max_depth_m, cfg);
  if (!fruit_mask.empty()) ridge.setTo(0, fruit_mask);
  if (cfg.exclude_leaf_colour && !hsv.empty()) {
    // Leaves stand in front of the foliage behind them too; their colour
    // (the same window as the colour rule's) tells them from bark.
    cv::Mat leaf;
    cv::inRange(hsv, cv::Scalar(colour.leaf_hue_lo, colour.leaf_sat_min, 0), cv::Scalar(colour.leaf_hue_hi, 255, 255),
                leaf);
    ridge.setTo(0, leaf);
  }
  if (cfg.open_kernel_px > 1)
    cv::morphologyEx(ridge, ridge, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(cfg.open_kernel_px, cfg.open_kernel_px)));
  keep_branch_shaped(ridge, depth_m, K, cfg);
  return ridge;
}

}  // namespace pushview
