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
  const double u_mid = box.x + 0.5 * (box.width - 1), v_mid = box.y + 0.5 * (box.height - 1);
  return {extent(box.x - 0.5, v_mid, box.x + box.width - 0.5, v_mid),
          extent(u_mid, box.y - 0.5, u_mid, box.y + box.height - 0.5)};
}

double depth_for_angular_size(double diameter_m, const cv::Rect& box, const Intrinsics& K) {
  const double u_mid = box.x + 0.5 * (box.width - 1), v_mid = box.y + 0.5 * (box.height - 1);
  const double distance = diameter_m / angular_extent(box, K).maxCoeff();
  return distance / pixel_ray(K, u_mid, v_mid).norm();
}

}  // namespace pushview
