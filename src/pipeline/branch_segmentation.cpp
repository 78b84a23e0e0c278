// Sec. V-B, branch segmentation in HSV (see branch_segmentation.hpp).
#include "pipeline/branch_segmentation.hpp"

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_depth.hpp"
#include "pipeline/colour_constancy.hpp"
#include "pipeline/components.hpp"

namespace pushview {

cv::Mat segment_branches(const cv::Mat& hsv, const cv::Mat& depth_m, const cv::Mat& fruit_mask, double max_depth_m,
                         const BranchSegmentationConfig& cfg) {
  cv::Mat out(hsv.size(), CV_8UC1);
  // Per-hue lookup: bark hues are the browns (reds to yellow-orange); any
  // hue counts when the pixel is nearly grey.
  uchar bark_hue[180];
  uchar leaf_hue[180];
  for (int h = 0; h < 180; ++h) {
    bark_hue[h] = (h <= 28 || h >= 165) ? 1 : 0;
    leaf_hue[h] = (h >= cfg.leaf_hue_lo && h <= cfg.leaf_hue_hi) ? 1 : 0;
  }
  const float zmax = static_cast<float>(max_depth_m);
  for (int r = 0; r < hsv.rows; ++r) {
    const cv::Vec3b* in = hsv.ptr<cv::Vec3b>(r);
    const float* z = depth_m.ptr<float>(r);
    const uchar* fm = fruit_mask.empty() ? nullptr : fruit_mask.ptr<uchar>(r);
    uchar* o = out.ptr<uchar>(r);
    for (int c = 0; c < hsv.cols; ++c) {
      const int h = in[c][0] % 180, s = in[c][1], v = in[c][2];
      bool b = z[c] > 0 && z[c] < zmax && v >= cfg.val_min && v <= cfg.val_max && !(fm && fm[c]);
      if (b) {
        const bool grey = s < 45;
        const bool leaf = leaf_hue[h] && s >= cfg.leaf_sat_min;
        b = !leaf && (grey || (bark_hue[h] && s <= cfg.sat_max));
      }
      o[c] = b ? 255 : 0;
    }
  }
  if (cfg.open_kernel_px > 1)
    cv::morphologyEx(out, out, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(cfg.open_kernel_px, cfg.open_kernel_px)));
  return out;
}

cv::Mat fruit_pixels_for_branches(const FruitBlob& target, const std::vector<FruitBlob>& candidates,
                                  const Intrinsics& K, const FruitSegmentationConfig& fruit,
                                  double min_inscribed_diameters) {
  cv::Mat out = target.mask.clone();
  for (const auto& c : candidates) {
    if (min_inscribed_diameters > 0 && c.depth_median_m > 0) {
      const double max_radius_px = largest_inscribed_disc(c.mask(c.bbox)).radius_px;
      const double expected_px = profile_for(fruit, c.type).diameter_m * K.fx / c.depth_median_m;
      if (2 * max_radius_px < min_inscribed_diameters * expected_px) continue;  // thin: bark
    }
    out(c.bbox) |= c.mask(c.bbox);
  }
  return out;
}

cv::Mat branch_hsv(const cv::Mat& bgr, const cv::Mat& depth_m, double max_depth_m, const ColourConstancyConfig& colour) {
  cv::Mat in_range;
  if (colour.enabled) in_range = (depth_m > 0) & (depth_m < static_cast<float>(max_depth_m));
  const cv::Mat normalised = normalise_colour(bgr, in_range, colour);
  cv::Mat hsv;
  cv::cvtColor(normalised, hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

cv::Mat segment_branches_bgr(const cv::Mat& bgr, const cv::Mat& depth_m, const cv::Mat& fruit_mask,
                             double max_depth_m, const ColourConstancyConfig& colour,
                             const BranchSegmentationConfig& cfg) {
  return segment_branches(branch_hsv(bgr, depth_m, max_depth_m, colour), depth_m, fruit_mask, max_depth_m, cfg);
}

cv::Mat segment_branches_fused(const cv::Mat& bgr, const cv::Mat& depth_m, const cv::Mat& depth_geometry_m,
                               const cv::Mat& fruit_mask, const Intrinsics& K, double max_depth_m,
                               const ColourConstancyConfig& colour, const BranchSegmentationConfig& cfg,
                               const BranchDepthConfig& depth_cfg) {
  const cv::Mat hsv = branch_hsv(bgr, depth_m, max_depth_m, colour);
  cv::Mat out = segment_branches(hsv, depth_m, fruit_mask, max_depth_m, cfg);
  if (!depth_cfg.enabled) return out;
  BranchDepthConfig filtered = depth_cfg;
  filtered.median_filter = false;  // depth_geometry_m is filtered already
  const cv::Mat from_depth =
      branch_pixels_from_depth(depth_geometry_m, hsv, fruit_mask, K, max_depth_m, cfg, filtered);
  if (depth_cfg.colour_max_width) {
    // The bark-coloured parts wider than a branch (a trunk or wall behind
    // the tree, the ground at dusk) are no branch a push moves; a closing
    // first, so that a speckled wide surface reads as wide.
    cv::Mat closed;
    cv::morphologyEx(out, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
    cv::Mat wide = closed.clone();
    remove_wide_parts(closed, depth_geometry_m, K, depth_cfg.max_width_m);
    wide.setTo(0, closed);  // what the filter removed
    out.setTo(0, wide);
  }
  if (depth_cfg.colour_support_m > 0) {
    // Colour pixels count only within colour_support_m (metric, at their own
    // depth) of depth evidence: a bark-coloured wall behind the tree is no branch.
    cv::Mat dist_px;
    cv::distanceTransform(from_depth == 0, dist_px, cv::DIST_L2, 3);
    const double f = 0.5 * (K.fx + K.fy);
    for (int r = 0; r < out.rows; ++r) {
      uchar* o = out.ptr<uchar>(r);
      const float* d = dist_px.ptr<float>(r);
      const float* z = depth_geometry_m.ptr<float>(r);
      for (int c = 0; c < out.cols; ++c)
        if (o[c] && d[c] * z[c] / f > depth_cfg.colour_support_m) o[c] = 0;
    }
  }
  out |= from_depth;
  return out;
}

}  // namespace pushview
