// Sec. IV-B to VI-A for one segmented fruit (see fruit_analysis.hpp).
#include "pipeline/fruit_analysis.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "pipeline/angular_size.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/roi.hpp"
#include "pipeline/sphere_completion.hpp"
#include "pipeline/view_frustum.hpp"
#include "pipeline/view_gradient.hpp"

namespace pushview {
namespace {

// Pixels of the ROI that stand in front of the fruit's silhouette: non-fruit
// pixels nearer than the visible fruit's median depth plus half a radius
// (OccluderMaskConfig).
// Depth holes (D435 edges) take the nearest non-fruit reading around them,
// and ROI pixels outside the image count as occluders (truncated fruit).
cv::Mat occluder_mask(const cv::Mat& depth_roi, const cv::Mat& visible_roi, const cv::Rect& roi, const cv::Size& image,
                      double z_fruit, double radius_m, double diameter_px, const OccluderMaskConfig& cfg) {
  cv::Mat z = depth_roi.clone();
  z.setTo(1e6f, (depth_roi <= 0) | (visible_roi > 0));
  const int hole_window =
      std::max(3, 2 * static_cast<int>(std::lround(0.5 * (cfg.hole_fill_diameters * diameter_px - 1))) + 1);
  cv::Mat filled;
  cv::erode(z, filled, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(hole_window, hole_window)));
  z = depth_roi.clone();
  filled.copyTo(z, depth_roi <= 0);
  cv::Mat occ = (z < static_cast<float>(z_fruit + cfg.depth_margin_radii * radius_m)) & (visible_roi == 0);
  cv::Mat inside = cv::Mat::zeros(roi.size(), CV_8UC1);
  const cv::Rect in_img = (roi & cv::Rect(0, 0, image.width, image.height)) - roi.tl();
  inside(in_img).setTo(255);
  occ.setTo(255, inside == 0);
  return occ;
}

// Fruit centre depth (docs/method.md): the depth at the completed centroid
// is often on the occluder, so take the visible median depth plus the
// radius, along the ray, of a completed mask whose box (in the image) is box.
double centre_depth_m(const cv::Rect& box, const Intrinsics& K, double z_vis) {
  const Eigen::Vector2d t = angular_extent(box, K);
  return z_vis + 0.25 * (t.x() + t.y()) * z_vis;
}

// Width and height in metres of that completed mask at the centre's
// distance along the ray through centre_px.
Eigen::Vector2d completed_size_m(const cv::Rect& box, const Eigen::Vector2d& centre_px, const Intrinsics& K,
                                 double z_vis) {
  const double distance = centre_depth_m(box, K, z_vis) * pixel_ray(K, centre_px.x(), centre_px.y()).norm();
  return angular_extent(box, K) * distance;
}

// The box of a mask of the ROI roi, in image pixels.
cv::Rect image_box(const cv::Mat& roi_mask, const cv::Rect& roi) { return cv::boundingRect(roi_mask) + roi.tl(); }

Eigen::Vector2d mask_size_px(const cv::Mat& mask) {
  const cv::Rect bb = cv::boundingRect(mask);
  return {double(bb.width), double(bb.height)};
}

// How far a diameter lies outside the profile's plausible range, as a share
// of the bound it passes, less the tolerance; <= 0 inside.
double range_excess(double d_m, const FruitProfile& p, double tolerance) {
  if (d_m > p.max_diameter_m) return d_m / p.max_diameter_m - 1 - tolerance;
  if (d_m < p.min_diameter_m) return 1 - d_m / p.min_diameter_m - tolerance;
  return -tolerance;
}

// Sec. IV-B with the size guard (CompletionGuardConfig, docs/method.md
// "Completion size guard"): the estimator's completed ROI mask, or the
// ellipse's when the estimator's diameter is implausible and the
// ellipse's is nearer the plausible range.
cv::Mat checked_completion(const CompletionInput& cin, const cv::Rect& roi, const CompletionEstimator& completion,
                           const FruitProfile& profile, const Intrinsics& K, const PipelineConfig& cfg) {
  auto complete = [&](const CompletionEstimator& e) {
    const CompletionOutput out = e.complete(cin);
    return out.full_mask.empty() ? cin.visible_mask.clone() : out.full_mask;
  };
  cv::Mat full = complete(completion);
  const CompletionGuardConfig& g = cfg.completion_guard;
  if (!g.enabled || completion.name() == "ellipse") return full;
  auto excess = [&](const cv::Mat& m) {
    const cv::Rect box = image_box(m, roi);
    return range_excess(completed_size_m(box, box_centre_px(box), K, cin.fruit_depth_m).maxCoeff(), profile,
                        g.size_tolerance);
  };
  const double own = excess(full);
  if (own <= 0) return full;
  cv::Mat geometric = complete(EllipseCompletion(cfg.ellipse));
  return excess(geometric) < own ? geometric : full;
}

// Free space (FreeSpaceConfig): where the camera sees past the fruit's
// depth, the fruit is not; the completion leaves those pixels.
void remove_seen_behind(cv::Mat& full_roi, const CompletionInput& cin, double radius_m, const FreeSpaceConfig& cfg) {
  const double z = cin.fruit_depth_m;
  const float z_behind = static_cast<float>(z + cfg.margin_radii * radius_m + cfg.noise_per_m2 * z * z);
  full_roi.setTo(0, (cin.depth_m > z_behind) & (cin.visible_mask == 0));
}

}  // namespace

// Sec. IV-B to VI-A for one segmented fruit: ROI, completion, occlusion
// ratio and view gradient, centre and size in 3D, view frustum.
FruitEstimate analyse_fruit(const FruitBlob& blob, const Frame& f, const PipelineConfig& cfg,
                            const CompletionEstimator& completion) {
  const double z_vis = blob.depth_median_m;
  const FruitProfile& profile = profile_for(cfg.fruit, blob.type);
  const double prior_px = profile.diameter_m * f.K.fx / z_vis;

  // Eq. (crop): the ROI D'_M, and what stands in front of the fruit in it.
  const cv::Rect roi = choose_roi(blob.bbox, prior_px, cfg.roi);
  CompletionInput cin;
  cin.visible_mask = crop_roi(blob.mask, roi);
  cin.depth_m = crop_roi(f.depth_m, roi);
  cin.fruit_depth_m = z_vis;
  cin.expected_diameter_px = prior_px;
  cin.occluder_mask = occluder_mask(cin.depth_m, cin.visible_mask, roi, f.bgr.size(), z_vis, 0.5 * profile.diameter_m,
                                    prior_px, cfg.occluder);

  // Sec. IV-B: the completed fruit M-hat', reinserted by r.
  cv::Mat full_roi = checked_completion(cin, roi, completion, profile, f.K, cfg);
  if (cfg.sphere_completion.enabled)
    widen_to_sphere(full_roi, roi, blob, f.depth_m, f.K, profile, cfg.sphere_completion);
  if (cfg.free_space.enabled) remove_seen_behind(full_roi, cin, 0.5 * profile.diameter_m, cfg.free_space);

  // Sec. V-A: occlusion ratio and view gradient.
  const ViewGradient g = view_gradient(cin.visible_mask, full_roi, cfg.view_gradient);
  FruitEstimate fruit;
  fruit.type = blob.type;
  fruit.mask_visible = blob.mask;
  fruit.mask_full = cv::Mat::zeros(f.bgr.size(), CV_8UC1);
  reinsert_roi(full_roi, roi, fruit.mask_full);
  fruit.roi = roi;
  fruit.occlusion_ratio = g.occlusion_ratio;
  fruit.occluded = g.occluded;
  fruit.view_gradient = g.o_f;
  fruit.visible_depth_m = z_vis;
  fruit.center_px = g.completed_centroid_px + Eigen::Vector2d(roi.x, roi.y);
  fruit.size_px = mask_size_px(full_roi);
  const cv::Rect box = image_box(full_roi, roi);
  fruit.center_m = backproject(f.K, fruit.center_px.x(), fruit.center_px.y(), centre_depth_m(box, f.K, z_vis));
  fruit.size_m = completed_size_m(box, fruit.center_px, f.K, z_vis);
  // Sec. VI-A: the view frustum.
  fruit.frustum = make_view_frustum(fruit.center_m, fruit.size_m, cfg.line_decision.frustum_margin);
  return fruit;
}

}  // namespace pushview
