// Sec. IV-A's search and the searches around it (see fruit_candidates.hpp).
#include "pipeline/fruit_candidates.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/colour_constancy.hpp"
#include "pipeline/fruit_at_pixel.hpp"

namespace pushview {
namespace {

// The segmentation config with every profile's saturation and value floors
// scaled (the pale and the dark searches below).
FruitSegmentationConfig with_scaled_floors(const FruitSegmentationConfig& fruit, double sat_scale, double val_scale) {
  FruitSegmentationConfig fc = fruit;
  for (FruitProfile* p : {&fc.apple, &fc.lemon, &fc.orange, &fc.apple_yellow, &fc.apple_green, &fc.lemon_green,
                          &fc.orange_green}) {
    p->sat_min *= sat_scale;
    p->val_min *= val_scale;
  }
  return fc;
}

// The central window of `share` of the frame's width and height
// (target.centre_window_share).
cv::Rect central_window(const cv::Size& image, double share) {
  const cv::Size size(static_cast<int>(std::lround(share * image.width)), static_cast<int>(std::lround(share * image.height)));
  return {(image.width - size.width) / 2, (image.height - size.height) / 2, size.width, size.height};
}

// The segmentation config of the search for fruit without depth: the green
// windows only with fruit.depthless_green, their pieces judged by outline.
FruitSegmentationConfig depthless_config(const FruitSegmentationConfig& fruit) {
  FruitSegmentationConfig fc = fruit;
  fc.depthless_pass = true;
  fc.green_cultivars = fruit.green_cultivars && fruit.depthless_green;
  return fc;
}

// The central window's fruits (target.centre_window_share) that no
// frame-wide candidate already covers by half of the smaller mask.
void add_centre_window_fruits(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                              const PipelineConfig& cfg, std::optional<FruitType> type, int max_candidates) {
  const double share = cfg.target.centre_window_share;
  if (!(share > 0)) return;
  const cv::Rect win = central_window(f.bgr.size(), share);
  for (FruitBlob& b : segment_fruit_in_window(hsv, f.depth_m, f.K, cfg.fruit, type, win, max_candidates)) {
    bool covered = false;
    for (const FruitBlob& c : candidates)
      covered = covered || cv::countNonZero(b.mask(b.bbox) & c.mask(b.bbox)) > 0.5 * std::min(b.area_px, c.area_px);
    if (!covered && static_cast<int>(candidates.size()) < kMaxRequestCandidates) candidates.push_back(std::move(b));
  }
}

cv::Point centre_pixel(const cv::Size& image) {
  return {static_cast<int>(std::lround(0.5 * (image.width - 1))), static_cast<int>(std::lround(0.5 * (image.height - 1)))};
}

// Whether some candidate's visible part holds the image centre pixel.
bool centre_held(const std::vector<FruitBlob>& candidates, const cv::Size& image) {
  const cv::Point p = centre_pixel(image);
  for (const FruitBlob& c : candidates)
    if (c.mask.at<uchar>(p)) return true;
  return false;
}

// The depth sphere at the image centre (target.centre_sphere) when no
// candidate's visible part holds the centre pixel, on the centre's own
// evidence floors (target.centre_sphere_*).
void add_centre_sphere(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                       const PipelineConfig& cfg, std::optional<FruitType> type) {
  if (centre_held(candidates, f.bgr.size())) return;
  const cv::Point2d centre(0.5 * (f.bgr.cols - 1), 0.5 * (f.bgr.rows - 1));
  if (std::optional<FruitBlob> b =
          fruit_sphere_at(hsv, f.depth_m, f.K, centre_sphere_config(cfg.fruit, cfg.target), type, centre))
    if (static_cast<int>(candidates.size()) < kMaxRequestCandidates) candidates.push_back(std::move(*b));
}

// Without a named pixel, when no candidate holds the image centre pixel:
// a blob without depth readings (on less than fruit.min_depth_coverage of
// it) that holds it, found in the central window
// (target.centre_window_share) at the depth its size gives. A fruit nearer
// than the sensor's minimum range has no depth, and the fruits found
// elsewhere in the frame, far behind, are not the one the camera is aimed
// at (fruit.depthless_fallback).
void add_depthless_centre_fruit(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                const PipelineConfig& cfg, std::optional<FruitType> type) {
  const double share = cfg.target.centre_window_share;
  if (!cfg.fruit.depthless_fallback || !(share > 0) || candidates.empty() || centre_held(candidates, f.bgr.size())) return;
  const cv::Point p = centre_pixel(f.bgr.size());
  const FruitSegmentationConfig fc = depthless_config(cfg.fruit);
  auto depthless_at_centre = [&](const cv::Rect& w) -> std::optional<FruitBlob> {
    for (FruitBlob& b : segment_fruit_in_window(hsv, f.depth_m, f.K, fc, type, w, cfg.fruit.max_candidates))
      if (b.mask.at<uchar>(p) &&
          cv::countNonZero(b.mask(b.bbox) & (f.depth_m(b.bbox) > cfg.fruit.min_depth_m)) < cfg.fruit.min_depth_coverage * b.area_px)
        return std::move(b);
    return std::nullopt;
  };
  std::optional<FruitBlob> b = depthless_at_centre(central_window(f.bgr.size(), share));
  if (!b) return;
  // A fruit that near may be larger than the window: once more in a window
  // of three times the blob's extent around it.
  const int ext = std::max(b->bbox.width, b->bbox.height);
  const cv::Rect around(b->bbox.x + b->bbox.width / 2 - 3 * ext / 2, b->bbox.y + b->bbox.height / 2 - 3 * ext / 2, 3 * ext, 3 * ext);
  if (std::optional<FruitBlob> whole = depthless_at_centre(around); whole && whole->area_px > b->area_px) b = std::move(whole);
  candidates.push_back(std::move(*b));
}

}  // namespace

bool pale_search(const FruitSegmentationConfig& fruit) {
  return fruit.pale_sat_floor_scale > 0 && fruit.pale_sat_floor_scale != 1.0;
}

FruitSegmentationConfig pale_config(const FruitSegmentationConfig& fruit) {
  return with_scaled_floors(fruit, fruit.pale_sat_floor_scale, 1.0);
}

double dark_floor_scale(const Frame& f, const PipelineConfig& cfg) {
  if (!cfg.fruit.dark_search) return 0;
  ColourConstancyConfig value_only = cfg.colour_constancy;
  value_only.white_balance = false;
  const double gain = colour_constancy_gains(f.bgr, cv::Mat(), value_only).bgr[0];
  return gain > 1.0 ? 1.0 / gain : 0;
}

FruitSegmentationConfig dark_config(const FruitSegmentationConfig& fruit, double scale) {
  return with_scaled_floors(fruit, 1.0, scale);
}

std::vector<FruitBlob> segment_fruit_without_depth(const cv::Mat& hsv, const Frame& f, const PipelineConfig& cfg,
                                                   std::optional<FruitType> type, int max_candidates) {
  return segment_fruit_candidates(hsv, f.depth_m, f.K, depthless_config(cfg.fruit), type, max_candidates);
}

FruitCandidates find_fruit_candidates(const cv::Mat& hsv, const Frame& f, const PipelineConfig& cfg,
                                      std::optional<FruitType> type, int max_candidates) {
  // A requested target: the frame's fruits first; when none is at the
  // pixel, the fruits of a window around it, whose histograms are the
  // fruit's there (fruit.request_window_diameters; target_choice.hpp).
  FruitCandidates out;
  std::vector<FruitBlob>& candidates = out.blobs;
  candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, cfg.fruit, type, max_candidates);
  if (!cfg.target_px) add_centre_window_fruits(candidates, hsv, f, cfg, type, max_candidates);
  if (!cfg.target_px && cfg.target.centre_depthless) add_depthless_centre_fruit(candidates, hsv, f, cfg, type);
  out.colour_found = candidates.size();
  if (!cfg.target_px && cfg.target.centre_sphere) add_centre_sphere(candidates, hsv, f, cfg, type);
  if (!cfg.target_px && candidates.empty() && cfg.fruit.depthless_fallback)
    candidates = segment_fruit_without_depth(hsv, f, cfg, type, max_candidates);
  if (!cfg.target_px && candidates.empty() && pale_search(cfg.fruit))
    candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, pale_config(cfg.fruit), type, max_candidates);
  if (!cfg.target_px && candidates.empty())
    if (const double dark = dark_floor_scale(f, cfg); dark > 0)
      candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, dark_config(cfg.fruit, dark), type, max_candidates);
  return out;
}

}  // namespace pushview
