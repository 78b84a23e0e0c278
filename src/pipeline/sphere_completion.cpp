// The depth sphere's silhouette beside the completion of Sec. IV-B (see
// sphere_completion.hpp; docs/method.md, "The depth sphere's silhouette").
#include "pipeline/sphere_completion.hpp"

#include <algorithm>

namespace pushview {

bool sphere_fit_trusted(const SphereFit& fit, const FruitProfile& profile, const SphereCompletionConfig& cfg,
                        double max_rms_vs_plane) {
  if (!fit.valid || fit.points < cfg.min_points || !(fit.plane_rms_m > 0)) return false;
  if (fit.rms_m > max_rms_vs_plane * fit.plane_rms_m) return false;
  return fit.radius_m >= cfg.min_radius_share * 0.5 * profile.min_diameter_m &&
         fit.radius_m <= cfg.max_radius_share * 0.5 * profile.max_diameter_m;
}

cv::Mat sphere_silhouette(const SphereFit& fit, const Intrinsics& K, const cv::Rect& roi, double radius_share) {
  cv::Mat out = cv::Mat::zeros(roi.size(), CV_8UC1);
  const Eigen::Vector3d& c_cam = fit.center_m;
  const double r_m = radius_share * fit.radius_m, r2 = r_m * r_m;
  if (c_cam.squaredNorm() <= r2) return out;  // the camera inside the sphere: no silhouette to trust
  for (int y = 0; y < roi.height; ++y) {
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < roi.width; ++x) {
      // A ray meets the sphere when the centre lies within the radius of
      // it, in front of the camera.
      const Eigen::Vector3d d_cam = pixel_ray(K, roi.x + x, roi.y + y).normalized();
      const double t = c_cam.dot(d_cam);
      if (t > 0 && c_cam.squaredNorm() - t * t <= r2) o[x] = 255;
    }
  }
  return out;
}

void widen_to_sphere(cv::Mat& full_roi, const cv::Rect& roi, const FruitBlob& blob, const cv::Mat& depth_m,
                     const Intrinsics& K, const FruitProfile& profile, const SphereCompletionConfig& cfg) {
  if (blob.type == FruitType::Lemon && !cfg.lemons) return;
  const SphereFit fit = fit_depth_sphere(blob.mask, depth_m, blob.bbox, K);
  // An estimator that grew the fruit over a neighbour or a leaf: what lies
  // well beyond the sphere is not this fruit.
  const double trim_max =
      blob.type_known ? cfg.trim_max_rms_vs_plane : std::min(cfg.trim_max_rms_vs_plane, cfg.max_rms_vs_plane);
  if (cfg.trim_radius_share > 0 && sphere_fit_trusted(fit, profile, cfg, trim_max))
    full_roi &= sphere_silhouette(fit, K, roi, cfg.trim_radius_share);
  if (sphere_fit_trusted(fit, profile, cfg, cfg.max_rms_vs_plane)) full_roi |= sphere_silhouette(fit, K, roi);
}

}  // namespace pushview
