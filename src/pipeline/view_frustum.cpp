// Sec. VI-A, view frustum (see view_frustum.hpp).
#include "pipeline/view_frustum.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace pushview {

ViewFrustum make_view_frustum(const Eigen::Vector3d& center_m, const Eigen::Vector2d& size_m, double margin) {
  ViewFrustum V;
  V.center_m = center_m;
  const Eigen::Vector3d z = center_m.normalized();
  // x_axis: the camera's x made orthogonal to the cone axis, so that the
  // semi-axis a follows the fruit's image width.
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY() - z * z.y();
  V.x_axis = x.normalized();
  V.y_axis = z.cross(V.x_axis).normalized();
  V.a_m = 0.5 * size_m.x() * margin;
  V.b_m = 0.5 * size_m.y() * margin;
  return V;
}

namespace {

struct Local {
  double x, y, z, L;
};

Local to_local(const ViewFrustum& V, const Eigen::Vector3d& p) {
  const double L = V.center_m.norm();
  const Eigen::Vector3d zax = V.center_m / L;
  return {p.dot(V.x_axis), p.dot(V.y_axis), p.dot(zax), L};
}

}  // namespace

bool inside_frustum(const ViewFrustum& V, const Eigen::Vector3d& p) {
  const Local q = to_local(V, p);
  if (q.z <= 0 || q.z > q.L || V.a_m <= 0 || V.b_m <= 0) return false;
  const double a = V.a_m * q.z / q.L, b = V.b_m * q.z / q.L;
  return (q.x * q.x) / (a * a) + (q.y * q.y) / (b * b) <= 1.0;
}

double distance_to_frustum(const ViewFrustum& V, const Eigen::Vector3d& p) {
  const Local q = to_local(V, p);
  if (q.z <= 0) return p.norm();  // behind the apex: the apex is nearest
  const double zc = std::min(q.z, q.L);
  const double a = std::max(V.a_m * zc / q.L, 1e-9), b = std::max(V.b_m * zc / q.L, 1e-9);
  const double rho = std::hypot(q.x, q.y);
  const double s = std::sqrt((q.x * q.x) / (a * a) + (q.y * q.y) / (b * b));
  double radial = 0.0;
  if (s > 1.0) {
    radial = rho - rho / s;  // along the radial line, out to the elliptical boundary
    const double half_angle = std::atan(0.5 * (V.a_m + V.b_m) / q.L);
    if (q.z <= q.L) radial *= std::cos(half_angle);
  }
  const double beyond = std::max(0.0, q.z - q.L);  // past the fruit: distance to the cap
  return std::hypot(radial, beyond);
}

SegmentFrustumRelation relate_segment(const ViewFrustum& V, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                      int samples) {
  SegmentFrustumRelation r;
  r.distance_m = 1e9;
  samples = std::max(samples, 2);
  bool prev_in = false;
  double prev_t = 0.0;
  auto at = [&](double t) { return Eigen::Vector3d(p0 + t * (p1 - p0)); };
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    const Eigen::Vector3d p = at(t);
    const bool in = inside_frustum(V, p);
    const double d = in ? 0.0 : distance_to_frustum(V, p);
    if (d < r.distance_m) {
      r.distance_m = d;
      r.closest_m = p;
    }
    if (in) r.intersects = true;
    if (i > 0 && in != prev_in) {
      // Bisection for the surface crossing between the two samples.
      double lo = prev_t, hi = t;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (inside_frustum(V, at(mid)) == prev_in) lo = mid;
        else hi = mid;
      }
      r.crossings_m.push_back(at(0.5 * (lo + hi)));
    }
    prev_in = in;
    prev_t = t;
  }
  return r;
}

}  // namespace pushview
