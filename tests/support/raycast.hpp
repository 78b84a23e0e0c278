// A tiny analytic ray caster for tests: ellipsoids and finite cylinders,
// rendered exactly into an RGB image, a metric depth image and an ID image,
// so that tests know the ground truth without any renderer.
#pragma once

#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/camera.hpp"
#include "pipeline/pipeline.hpp"

namespace pushview::test {

struct Ellipsoid {
  Eigen::Vector3d c;
  Eigen::Vector3d radii;
  cv::Vec3b bgr;
};

struct Cylinder {
  Eigen::Vector3d a, b;
  double radius;
  cv::Vec3b bgr;
};

struct RayScene {
  Intrinsics K;
  std::vector<Ellipsoid> ellipsoids;
  std::vector<Cylinder> cylinders;
  cv::Vec3b background{60, 110, 70};  // dull foliage green, no depth unless background_z > 0
  double background_z = 0.0;
};

// Smallest t > 0 with o + t d on the ellipsoid, or +inf.
inline double hit(const Ellipsoid& e, const Eigen::Vector3d& d) {
  const Eigen::Vector3d o = -e.c.cwiseQuotient(e.radii), dd = d.cwiseQuotient(e.radii);
  const double A = dd.squaredNorm(), B = 2 * o.dot(dd), C = o.squaredNorm() - 1;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (-B - std::sqrt(disc)) / (2 * A);
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

inline double hit(const Cylinder& c, const Eigen::Vector3d& d) {
  const Eigen::Vector3d ax = (c.b - c.a).normalized();
  const double L = (c.b - c.a).norm();
  const Eigen::Vector3d o = -c.a;  // ray origin (camera centre) relative to a
  const Eigen::Vector3d dp = d - ax * d.dot(ax), op = o - ax * o.dot(ax);
  const double A = dp.squaredNorm(), B = 2 * dp.dot(op), C = op.squaredNorm() - c.radius * c.radius;
  const double disc = B * B - 4 * A * C;
  if (disc < 0 || A < 1e-15) return std::numeric_limits<double>::infinity();
  for (double t : {(-B - std::sqrt(disc)) / (2 * A), (-B + std::sqrt(disc)) / (2 * A)}) {
    if (t <= 0) continue;
    const double s = (o + t * d).dot(ax);
    if (s >= 0 && s <= L) return t;
  }
  return std::numeric_limits<double>::infinity();
}

struct Rendered {
  Frame frame;
  cv::Mat ids;  // CV_32S: -1 background, i for ellipsoid i, 1000 + j for cylinder j
};

inline Rendered render(const RayScene& s) {
  Rendered r;
  r.frame.K = s.K;
  r.frame.bgr = cv::Mat(s.K.height, s.K.width, CV_8UC3, cv::Scalar(s.background[0], s.background[1], s.background[2]));
  r.frame.depth_m = cv::Mat(s.K.height, s.K.width, CV_32FC1, cv::Scalar(s.background_z));
  r.ids = cv::Mat(s.K.height, s.K.width, CV_32S, cv::Scalar(-1));
  const Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.6, -1.0).normalized();
  for (int v = 0; v < s.K.height; ++v)
    for (int u = 0; u < s.K.width; ++u) {
      const Eigen::Vector3d d = pixel_ray(s.K, u, v);  // d.z() == 1, so t is z
      double best = std::numeric_limits<double>::infinity();
      int id = -1;
      Eigen::Vector3d n(0, 0, -1);
      cv::Vec3b col;
      for (size_t i = 0; i < s.ellipsoids.size(); ++i) {
        const double t = hit(s.ellipsoids[i], d);
        if (t < best) {
          best = t, id = static_cast<int>(i), col = s.ellipsoids[i].bgr;
          const Eigen::Vector3d p = t * d - s.ellipsoids[i].c;
          n = p.cwiseQuotient(s.ellipsoids[i].radii.cwiseProduct(s.ellipsoids[i].radii)).normalized();
        }
      }
      for (size_t j = 0; j < s.cylinders.size(); ++j) {
        const double t = hit(s.cylinders[j], d);
        if (t < best) {
          best = t, id = 1000 + static_cast<int>(j), col = s.cylinders[j].bgr;
          const Eigen::Vector3d ax = (s.cylinders[j].b - s.cylinders[j].a).normalized();
          const Eigen::Vector3d p = t * d - s.cylinders[j].a;
          n = (p - ax * p.dot(ax)).normalized();
        }
      }
      if (id < 0) continue;
      const double shade = 0.55 + 0.45 * std::max(0.0, -n.dot(light));
      r.frame.bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(col[0] * shade),
                                                  cv::saturate_cast<uchar>(col[1] * shade),
                                                  cv::saturate_cast<uchar>(col[2] * shade));
      r.frame.depth_m.at<float>(v, u) = static_cast<float>(best);
      r.ids.at<int>(v, u) = id;
    }
  return r;
}

inline double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero((a > 0) & (b > 0));
  const double uni = cv::countNonZero((a > 0) | (b > 0));
  return uni > 0 ? inter / uni : 0.0;
}

// Angle (rad) between two lines' directions, and the larger distance of a
// segment's end points to the infinite line through (a, b).
inline double line_angle(const Eigen::Vector3d& d1, const Eigen::Vector3d& d2) {
  return std::acos(std::min(1.0, std::abs(d1.normalized().dot(d2.normalized()))));
}
inline double max_endpoint_distance(const Segment3D& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = (b - a).normalized();
  auto dist = [&](const Eigen::Vector3d& p) { return (p - a - d * (p - a).dot(d)).norm(); };
  return std::max(dist(s.p0_m), dist(s.p1_m));
}

// Which of the objects `object_ids` (ids of render()) the result's visible
// fruit overlaps most: -1 none of them, -2 no fruit at all.
inline int chosen_object(const PipelineResult& r, const cv::Mat& ids, std::initializer_list<int> object_ids) {
  if (!r.fruit) return -2;
  int best = -1, best_n = 0;
  for (int id : object_ids) {
    const int n = cv::countNonZero(r.fruit->mask_visible & (ids == id));
    if (n > best_n) best = id, best_n = n;
  }
  return best;
}

// A pinhole camera with its principal point at the image centre.
inline Intrinsics centred_camera(int w, int h, double f) {
  Intrinsics K;
  K.width = w, K.height = h, K.fx = K.fy = f, K.cx = 0.5 * (w - 1), K.cy = 0.5 * (h - 1);
  return K;
}

// A RealSense D435's colour camera at 640x480.
inline Intrinsics d435() { return centred_camera(640, 480, 615.0); }

// Stereo-like depth noise on the valid readings: sigma = sigma_per_m2 z^2.
inline void add_depth_noise(cv::Mat& depth_m, std::mt19937& rng, double sigma_per_m2) {
  std::normal_distribution<double> n01(0, 1);
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u) {
      float& d = depth_m.at<float>(v, u);
      if (d > 0) d = static_cast<float>(d + sigma_per_m2 * d * d * n01(rng));
    }
}

}  // namespace pushview::test
