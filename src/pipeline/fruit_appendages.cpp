// Sec. IV-A: thin appendages of the visible fruit (fruit_appendages.hpp;
// docs/method.md, "Thin appendages of the visible fruit").
#include "pipeline/fruit_appendages.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/components.hpp"

namespace pushview {

FruitBlob prune_appendages(const FruitBlob& blob, const Intrinsics& K, const FruitSegmentationConfig& fruit,
                           const AppendageConfig& cfg) {
  if (cfg.disc_diameters <= 0 || blob.depth_median_m <= 0 || blob.area_px <= 0) return blob;
  const double diameter_px = profile_for(fruit, blob.type).diameter_m * K.fx / blob.depth_median_m;
  const int r = static_cast<int>(std::lround(0.5 * cfg.disc_diameters * diameter_px));
  if (r < 1) return blob;
  // Work on the blob's box with a margin, so that the opening sees no border.
  const cv::Rect image(0, 0, blob.mask.cols, blob.mask.rows);
  const cv::Rect box = cv::Rect(blob.bbox.x - r - 1, blob.bbox.y - r - 1, blob.bbox.width + 2 * r + 2,
                                blob.bbox.height + 2 * r + 2) & image;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  cv::Mat opened;
  cv::morphologyEx(blob.mask(box), opened, cv::MORPH_OPEN, disc, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  const double kept = cv::countNonZero(opened);
  if (kept < cfg.min_kept_share * blob.area_px) return blob;
  // The opening also rounds the body's corners; only whole appendages go:
  // pixels of M within the disc's reach of the opened body stay.
  cv::Mat reach;
  cv::dilate(opened, reach, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)), cv::Point(-1, -1),
             std::max(1, static_cast<int>(std::lround(cfg.corner_reach_radii * r))));
  // A thin piece that stays within the largest plausible fruit radius of
  // the body's centre is fruit cut thin by occluders (a crescent between a
  // branch and a leaf); only pieces reaching beyond it are appendages.
  const cv::Moments mo = cv::moments(opened, true);
  const cv::Point2d centre(mo.m10 / mo.m00, mo.m01 / mo.m00);
  const double r_max = 0.5 * plausible_diameters(fruit, blob.type).second * K.fx / blob.depth_median_m;
  cv::Mat thin = blob.mask(box) & ~reach;
  const Components parts = connected_components(thin);
  std::vector<int> outside(parts.stats.size(), 0);
  for (int v = 0; v < thin.rows; ++v)
    for (int u = 0; u < thin.cols; ++u) {
      const int l = parts.labels.at<int>(v, u);
      if (l > 0 && std::hypot(u - centre.x, v - centre.y) > r_max) ++outside[static_cast<size_t>(l)];
    }
  for (int v = 0; v < thin.rows; ++v)
    for (int u = 0; u < thin.cols; ++u) {
      const int l = parts.labels.at<int>(v, u);
      if (l > 0 && outside[static_cast<size_t>(l)] <= cfg.max_outside_share * parts.stats[static_cast<size_t>(l)].area)
        reach.at<uchar>(v, u) = 255;
    }
  FruitBlob out = blob;
  // A new buffer: out.mask shares blob's until then, and assigning
  // Mat::zeros would write into it.
  out.mask = cv::Mat(blob.mask.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat roi = out.mask(box);
  cv::bitwise_and(blob.mask(box), reach, roi);
  const cv::Rect b = cv::boundingRect(out.mask(box));
  out.bbox = cv::Rect(b.x + box.x, b.y + box.y, b.width, b.height);
  out.area_px = cv::countNonZero(out.mask(out.bbox));
  return out;
}

}  // namespace pushview
