// Angular size of an image box (angular_size.hpp; docs/method.md, stages 1 and 6).
#include "pipeline/angular_size.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace pushview {

Eigen::Vector2d angular_extent(const cv::Rect& box, const Intrinsics& K) {
  auto extent = [&](double u0, double v0, double u1, double v1) {
    const Eigen::Vector3d a = pixel_ray(K, u0, v0), b = pixel_ray(K, u1, v1);
    return 2 * std::tan(0.5 * std::atan2(a.cross(b).norm(), a.dot(b)));
  };
  const Eigen::Vector2d mid = box_centre_px(box);
  return {extent(box.x - 0.5, mid.y(), box.x + box.width - 0.5, mid.y()),
          extent(mid.x(), box.y - 0.5, mid.x(), box.y + box.height - 0.5)};
}

double depth_for_angular_size(double diameter_m, const cv::Rect& box, const Intrinsics& K) {
  const Eigen::Vector2d mid = box_centre_px(box);
  const double distance = diameter_m / angular_extent(box, K).maxCoeff();
  return distance / pixel_ray(K, mid.x(), mid.y()).norm();
}

}  // namespace pushview
