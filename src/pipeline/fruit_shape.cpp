// Shape evidence: compactness and a depth sphere fit (see fruit_shape.hpp).
#include "pipeline/fruit_shape.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace pushview {
namespace {

constexpr int kMaxFitPoints = 600;  // subsampled: the fit is a 4x4 solve, the cost is the points
constexpr int kTrimRounds = 2;
constexpr double kTrimMedians = 3.0;  // outliers: residual above this many median residuals
constexpr double kMinTrimM = 0.003;   // but never below the sensor noise (m)

// Algebraic sphere: |p|^2 = 2 c . p + (r^2 - |c|^2), linear in (c, k),
// centred on the mean for conditioning.
bool algebraic_sphere(const std::vector<Eigen::Vector3d>& pts, SphereFit& fit) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::MatrixXd A(pts.size(), 4);
  Eigen::VectorXd y(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d q = pts[i] - mean;
    A.row(static_cast<Eigen::Index>(i)) << 2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0;
    y(static_cast<Eigen::Index>(i)) = q.squaredNorm();
  }
  const Eigen::Vector4d s = A.colPivHouseholderQr().solve(y);
  const Eigen::Vector3d c = s.head<3>();
  const double r2 = s(3) + c.squaredNorm();
  if (!(r2 > 0) || !std::isfinite(r2)) return false;
  fit.radius_m = std::sqrt(r2);
  fit.center_m = c + mean;
  return true;
}

}  // namespace

SphereFit fit_depth_sphere(const cv::Mat& mask, const cv::Mat& depth_m, const cv::Rect& box, const Intrinsics& K) {
  SphereFit fit;
  const cv::Rect b = box & cv::Rect(0, 0, mask.cols, mask.rows);
  int total = 0;
  for (int r = b.y; r < b.y + b.height; ++r)
    for (int c = b.x; c < b.x + b.width; ++c) total += (mask.at<uchar>(r, c) && depth_m.at<float>(r, c) > 0) ? 1 : 0;
  if (total < 10) return fit;
  const int stride = std::max(1, static_cast<int>(std::sqrt(double(total) / kMaxFitPoints)));
  std::vector<Eigen::Vector3d> pts;
  for (int r = b.y; r < b.y + b.height; r += stride)
    for (int c = b.x; c < b.x + b.width; c += stride) {
      const float z = depth_m.at<float>(r, c);
      if (mask.at<uchar>(r, c) && z > 0) pts.push_back(backproject(K, c, r, z));
    }
  if (pts.size() < 10) return fit;
  // Trimmed fit: pixels of a neighbour or an occluder edge that slipped
  // into the mask are outliers of the first fit; refit without them.
  std::vector<Eigen::Vector3d> inliers = pts;
  for (int round = 0; round < kTrimRounds; ++round) {
    if (!algebraic_sphere(inliers, fit)) return SphereFit{};
    std::vector<double> res;
    res.reserve(pts.size());
    for (const auto& p : pts) res.push_back(std::abs((p - fit.center_m).norm() - fit.radius_m));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double keep = std::max(kMinTrimM, kTrimMedians * sorted[sorted.size() / 2]);
    inliers.clear();
    for (size_t i = 0; i < pts.size(); ++i)
      if (res[i] <= keep) inliers.push_back(pts[i]);
    if (inliers.size() < 10) return SphereFit{};
  }
  if (!algebraic_sphere(inliers, fit)) return SphereFit{};
  double ss = 0;
  for (const auto& p : inliers) {
    const double d = (p - fit.center_m).norm() - fit.radius_m;
    ss += d * d;
  }
  fit.rms_m = std::sqrt(ss / double(inliers.size()));
  // The best plane through the same points (smallest principal variance):
  // under heavy depth noise a sphere fits anything, and only a sphere that
  // explains much more than a plane shows a fruit's bulge.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : inliers) mean += p;
  mean /= double(inliers.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : inliers) cov += (p - mean) * (p - mean).transpose();
  cov /= double(inliers.size());
  fit.plane_rms_m = std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0)));
  fit.points = static_cast<int>(inliers.size());
  fit.valid = inliers.size() >= 0.5 * pts.size();  // most of the part must be that sphere
  return fit;
}

ShapeEvidence fruit_shape_evidence(const cv::Mat& mask, const cv::Mat& depth_m, const cv::Rect& bbox,
                                   const Intrinsics& K, double z_median, const FruitProfile& profile,
                                   const FruitShapeConfig& cfg) {
  ShapeEvidence ev;
  if (z_median <= 0 || bbox.area() <= 0) return ev;
  const double r_px = 0.5 * profile.diameter_m * K.fx / z_median;
  const double area = cv::countNonZero(mask(bbox));
  if (area < cfg.min_support_disc * CV_PI * r_px * r_px) return ev;
  // Compact and convex: a fruit's visible part fills its hull (leaf clumps
  // and bark edges do not).
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask(bbox).clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  double hull_area = 0;
  for (const auto& ct : contours) {
    std::vector<cv::Point> hull;
    cv::convexHull(ct, hull);
    hull_area += cv::contourArea(hull);
  }
  ev.solidity = hull_area > 0 ? std::min(1.0, area / hull_area) : 0.0;
  ev.fit = fit_depth_sphere(mask, depth_m, bbox, K);
  if (!ev.fit.valid || ev.fit.points < cfg.min_points) return ev;
  ev.judged = true;
  // The depth must bulge towards the camera (sphere centre behind the
  // surface) with a fruit's radius.
  const double r_lo = cfg.sphere_radius_lo * 0.5 * profile.min_diameter_m;
  const double r_hi = cfg.sphere_radius_hi * 0.5 * profile.max_diameter_m;
  ev.sphere = ev.fit.center_m.z() > z_median && ev.fit.radius_m >= r_lo && ev.fit.radius_m <= r_hi &&
              (ev.fit.rms_m <= cfg.max_rms_radii * ev.fit.radius_m ||
               (ev.fit.rms_m <= cfg.rms_noise_per_m2 * z_median * z_median &&
                ev.fit.rms_m <= cfg.noisy_sphere_vs_plane * ev.fit.plane_rms_m &&
                ev.fit.center_m.z() - z_median >= cfg.noisy_min_bulge_radii * ev.fit.radius_m));
  ev.not_round = ev.fit.center_m.z() <= z_median || ev.fit.radius_m > r_hi;
  return ev;
}

std::vector<SphereSeed> depth_sphere_seeds(const cv::Mat& mask, const cv::Mat& depth_m, double fx,
                                           double diameter_m, const FruitShapeConfig& cfg) {
  constexpr int kRing = 16;
  double cs[kRing], sn[kRing];
  for (int k = 0; k < kRing; ++k) cs[k] = std::cos(2 * CV_PI * k / kRing), sn[k] = std::sin(2 * CV_PI * k / kRing);
  const double radius_m = 0.5 * diameter_m;
  std::vector<SphereSeed> found;
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    const float* z = depth_m.ptr<float>(r);
    for (int c = 0; c < mask.cols; ++c) {
      if (!m[c] || z[c] <= 0) continue;
      const double r_px = radius_m * fx / z[c];
      if (r_px < 2) continue;
      // A grid of a quarter radius (at least 2 px): the front is found within that, at a
      // sixteenth of the cost.
      const int step = std::max(2, static_cast<int>(0.25 * r_px));
      if (r % step != 0 || c % step != 0) continue;
      // Ring points on something nearer (an occluder) or without a reading
      // neither support nor refute the sphere; the others must be on it.
      auto ring_at = [&](double radii, int& on, int& off, double& bulge) {
        const double ring = radii * r_px;
        on = 0, off = 0;
        double dz_sum = 0;
        for (int k = 0; k < kRing; ++k) {
          const int x = cvRound(c + ring * cs[k]), y = cvRound(r + ring * sn[k]);
          if (x < 0 || y < 0 || x >= mask.cols || y >= mask.rows) continue;
          const float zq = depth_m.at<float>(y, x);
          const double dz = zq - z[c];
          if (zq <= 0 || dz < -0.15 * radius_m) continue;
          if (!mask.at<uchar>(y, x) || dz > 0.9 * radius_m) {
            ++off;
            continue;
          }
          ++on, dz_sum += dz;
        }
        bulge = on > 0 ? dz_sum / on / radius_m : 0.0;
      };
      int on = 0, off = 0;
      double bulge = 0;
      ring_at(cfg.seed_ring_radii, on, off, bulge);
      if (on < cfg.seed_min_ring_share * kRing || on < cfg.seed_min_surface_share * (on + off)) continue;
      if (bulge < cfg.seed_bulge_lo || bulge > cfg.seed_bulge_hi) continue;
      // Curved, not a tilted or folded plane: further out the surface
      // recedes faster (a sphere: 0.47 R at 0.85 R against 0.2 R at 0.6 R).
      int on_out = 0, off_out = 0;
      double bulge_out = 0;
      ring_at(cfg.seed_outer_ring_radii, on_out, off_out, bulge_out);
      if (on_out < kRing / 4 || bulge_out < bulge + cfg.seed_min_curvature) continue;
      found.push_back({cv::Point(c, r), z[c], r_px, double(on) / kRing});
    }
  }
  // The best seed per expected radius: the highest ring share, then the
  // nearest (a sphere's front is its nearest point).
  std::sort(found.begin(), found.end(), [](const SphereSeed& a, const SphereSeed& b) {
    return a.score != b.score ? a.score > b.score : a.z_m < b.z_m;
  });
  std::vector<SphereSeed> kept;
  cv::Mat taken = cv::Mat::zeros(mask.size(), CV_8UC1);
  for (const SphereSeed& s : found) {
    if (taken.at<uchar>(s.px)) continue;
    kept.push_back(s);
    cv::circle(taken, s.px, static_cast<int>(std::ceil(s.radius_px)), 255, cv::FILLED);
    if (static_cast<int>(kept.size()) >= cfg.seed_max) break;
  }
  return kept;
}

}  // namespace pushview
