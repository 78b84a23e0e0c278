// The visible fruit grown on its own surface in the depth (see
// fruit_surface_grow.hpp; docs/method.md, "The visible fruit grown on its
// surface").
#include "pipeline/fruit_surface_grow.hpp"

#include "pipeline/components.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

namespace pushview {
namespace {

struct Sphere {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = 0;
};

// M's readings as camera points, every stride-th in u and v so that at most
// about max_points enter the fit.
// Readings nearer M's edge than edge_px are left out: at a silhouette the
// sensor mixes the fruit's depth with what is behind it.
std::vector<Eigen::Vector3d> mask_points(const FruitBlob& b, const cv::Mat& depth_m, const Intrinsics& K,
                                         int max_points, double edge_px) {
  const cv::Mat dist = distance_inside(b.mask(b.bbox));
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(b.area_px / std::max(1, max_points)))));
  std::vector<Eigen::Vector3d> pts;
  for (int v = b.bbox.y; v < b.bbox.y + b.bbox.height; v += stride) {
    const uchar* m = b.mask.ptr<uchar>(v);
    const float* z = depth_m.ptr<float>(v);
    const float* d = dist.ptr<float>(v - b.bbox.y);
    for (int u = b.bbox.x; u < b.bbox.x + b.bbox.width; u += stride)
      if (m[u] && z[u] > 0 && d[u - b.bbox.x] >= edge_px) pts.push_back(backproject(K, u, v, z[u]));
  }
  return pts;
}

// The centre of a sphere of radius r through the points, by Gauss-Newton
// from a start r behind their centroid along its ray. The radius is the
// profile's (a free radius on a noisy cap of a few centimetres is no
// better than the noise), so the fit says where the fruit's surface runs.
std::optional<Sphere> fit_centre(const std::vector<Eigen::Vector3d>& pts, double r) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Sphere s{mean + r * mean.normalized(), r};
  for (int it = 0; it < 8; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : pts) {
      const Eigen::Vector3d d = p - s.c;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector3d J = -d / n;
      JtJ += J * J.transpose();
      Jtr += J * (n - r);
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return std::nullopt;
    s.c += step;
    if (step.norm() < 1e-5) break;
  }
  return s;
}

double rms_residual(const std::vector<Eigen::Vector3d>& pts, const Sphere& s) {
  double sum = 0;
  for (const auto& p : pts) sum += std::pow((p - s.c).norm() - s.r, 2);
  return std::sqrt(sum / std::max<size_t>(1, pts.size()));
}

// The range (m) along pixel (u, v)'s ray to the sphere's camera-side
// surface, or none when the ray misses the sphere.
std::optional<double> front_range(const Intrinsics& K, int u, int v, const Sphere& s) {
  const Eigen::Vector3d d = backproject(K, u, v, 1.0).normalized();
  const double b = d.dot(s.c), disc = b * b - (s.c.squaredNorm() - s.r * s.r);
  if (disc <= 0 || b <= 0) return std::nullopt;
  return b - std::sqrt(disc);
}

// How near the sphere's surface a reading at depth z must lie: a share of
// the radius, or the sensor's noise at z where that is more.
double surface_tolerance(const SurfaceGrowConfig& cfg, const Sphere& s, double z) {
  return std::max(cfg.tolerance_radii * s.r, cfg.noise_sigmas * cfg.noise_per_m2 * z * z);
}

// The largest RMS residual of an accepted fit: a share of the radius, or
// the sensor's noise at the sphere's front where that is more (a far
// fruit's readings scatter by more than 0.12 radii).
double max_rms(const SurfaceGrowConfig& cfg, const Sphere& s) {
  const double z_front = s.c.z() - s.r;
  return std::max(cfg.max_rms_radii * s.r, cfg.max_rms_noise_sigmas * cfg.noise_per_m2 * z_front * z_front);
}

// Whether candidate o shares over half of the smaller of the two masks with
// blob b: the same fruit, found by two searches.
bool same_fruit(const FruitBlob& o, const FruitBlob& b) {
  const cv::Rect both = o.bbox & b.bbox;
  if (both.area() == 0) return false;
  const auto area = [](const FruitBlob& x) { return x.area_px > 0 ? x.area_px : cv::countNonZero(x.mask); };
  return 2 * cv::countNonZero(o.mask(both) & b.mask(both)) > std::min(area(o), area(b));
}

// The pixels of `pieces` (work-sized) whose reading lies where their ray
// meets the sphere's camera-side surface, within the tolerance along the
// ray. Near the rim the surface runs along the ray, and a distance to the
// surface holds any depth there; a piece joined across an occluder must
// show the sphere where its depth says something.
cv::Mat on_front_along_ray(const cv::Mat& pieces, const cv::Rect& work, const cv::Mat& depth_m, const Intrinsics& K,
                           const Sphere& s, const SurfaceGrowConfig& cfg) {
  cv::Mat out = cv::Mat::zeros(pieces.size(), CV_8UC1);
  for (int v = 0; v < pieces.rows; ++v) {
    const uchar* p = pieces.ptr<uchar>(v);
    const float* z = depth_m.ptr<float>(v + work.y) + work.x;
    uchar* o = out.ptr<uchar>(v);
    for (int u = 0; u < pieces.cols; ++u) {
      if (!p[u] || !(z[u] > 0)) continue;
      const std::optional<double> front = front_range(K, u + work.x, v + work.y, s);
      const double range = backproject(K, u + work.x, v + work.y, z[u]).norm();
      if (front && std::abs(range - *front) <= cfg.bridge_ray_tolerance * surface_tolerance(cfg, s, z[u])) o[u] = 255;
    }
  }
  return out;
}

// Marks (255) the pixels of `work` inside the sphere's silhouette whose
// reading lies in front of its surface by more than the tolerance, or that
// have no reading: what hides the fruit there, or the unknown. linked is
// work-sized.
void add_occluders_in_silhouette(cv::Mat& linked, const cv::Rect& work, const cv::Mat& depth_m, const Intrinsics& K,
                                 const Sphere& s, const SurfaceGrowConfig& cfg) {
  if (!(s.c.norm() > s.r)) return;  // the camera inside the sphere: no silhouette
  for (int v = work.y; v < work.y + work.height; ++v) {
    const float* z = depth_m.ptr<float>(v);
    uchar* l = linked.ptr<uchar>(v - work.y) - work.x;
    for (int u = work.x; u < work.x + work.width; ++u) {
      if (l[u]) continue;
      const std::optional<double> front = front_range(K, u, v, s);
      if (!front) continue;  // outside the silhouette
      if (!(z[u] > 0) || backproject(K, u, v, z[u]).norm() < *front - surface_tolerance(cfg, s, z[u])) l[u] = 255;
    }
  }
}

}  // namespace

FruitBlob grow_on_surface(const FruitBlob& blob, const cv::Mat& depth_m, const Intrinsics& K,
                          const FruitSegmentationConfig& fruit, const std::vector<FruitBlob>& others,
                          const SurfaceGrowConfig& cfg) {
  if (!cfg.enabled || blob.mask.empty() || depth_m.size() != blob.mask.size()) return blob;
  const FruitProfile& p = profile_for(fruit, blob.type);
  const double edge_px = cfg.edge_radii * 0.5 * p.diameter_m * K.fx / std::max(1e-6, blob.depth_median_m);
  std::vector<Eigen::Vector3d> pts = mask_points(blob, depth_m, K, cfg.max_points, edge_px);
  if (static_cast<int>(pts.size()) < cfg.min_points) {
    // A sliver between occluders has no inside: all its readings, or none.
    if (cfg.sliver_min_points <= 0) return blob;
    pts = mask_points(blob, depth_m, K, cfg.max_points, 0);
    if (static_cast<int>(pts.size()) < cfg.sliver_min_points) return blob;
  }
  // The radius: the profile's typical one, or the visible part's half
  // extent when that is larger, within the plausible range.
  const double extent_r = 0.5 * std::max(blob.bbox.width, blob.bbox.height) * blob.depth_median_m / K.fx;
  const double r = std::clamp(std::max(0.5 * p.diameter_m, extent_r), 0.5 * p.min_diameter_m, 0.5 * p.max_diameter_m);
  const std::optional<Sphere> s = fit_centre(pts, r);
  // A sphere of a plausible fruit that the readings fit, centred behind
  // the visible surface (a flat or concave patch fits a huge or a reversed one).
  if (!s || s->c.z() <= blob.depth_median_m || rms_residual(pts, *s) > max_rms(cfg, *s)) return blob;

  // The sphere's silhouette box; readings on its camera-side surface join.
  const Eigen::Vector2d c_px = project_px(K, s->c);
  const double r_px = 1.1 * s->r * std::max(K.fx, K.fy) / std::max(1e-6, s->c.z() - s->r);
  const double far_px = 4.0 * (depth_m.cols + depth_m.rows);  // a centre far off the image: nothing to grow
  if (!c_px.allFinite() || !(r_px < far_px) || c_px.cwiseAbs().maxCoeff() > far_px) return blob;
  const cv::Rect image(0, 0, depth_m.cols, depth_m.rows);
  const cv::Rect box = cv::Rect(static_cast<int>(std::floor(c_px.x() - r_px)), static_cast<int>(std::floor(c_px.y() - r_px)),
                                static_cast<int>(std::ceil(2 * r_px)) + 1, static_cast<int>(std::ceil(2 * r_px)) + 1) &
                       image;
  if (box.empty()) return blob;
  // Work inside the box and M's own box only.
  const cv::Rect work = box | blob.bbox;
  cv::Mat taken = cv::Mat::zeros(work.size(), CV_8UC1);  // other fruit never join
  for (const FruitBlob& o : others) {
    const bool other = o.mask.size() == blob.mask.size() && o.mask.data != blob.mask.data;
    if (other && !(cfg.same_fruit_joins && same_fruit(o, blob))) taken |= o.mask(work);
  }
  cv::Mat grown = blob.mask.clone();
  for (int v = box.y; v < box.y + box.height; ++v) {
    const float* z = depth_m.ptr<float>(v);
    const uchar* t = taken.ptr<uchar>(v - work.y) - work.x;
    uchar* g = grown.ptr<uchar>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (g[u] || t[u] || !(z[u] > 0)) continue;
      const Eigen::Vector3d q = backproject(K, u, v, z[u]);
      if (q.z() < s->c.z() && std::abs((q - s->c).norm() - s->r) <= surface_tolerance(cfg, *s, z[u])) g[u] = 255;
    }
  }
  // Only what touches M: a neighbour's surface grazing the sphere does not.
  // With bridge_occluders, through what hides the fruit's surface inside its
  // silhouette too (a branch across the fruit leaves its pieces apart).
  cv::Mat grown_work = grown(work);
  const cv::Mat m_work = blob.mask(work);
  cv::Mat kept = components_touching(grown_work, m_work);
  if (cfg.bridge_occluders) {
    cv::Mat linked = grown_work.clone();
    add_occluders_in_silhouette(linked, work, depth_m, K, *s, cfg);
    const cv::Mat bridged = components_touching(linked, m_work) & grown_work & ~kept;
    kept |= on_front_along_ray(bridged, work, depth_m, K, *s, cfg);
  }
  kept.copyTo(grown_work);
  FruitBlob out = blob;
  out.mask = grown;
  out.bbox = cv::boundingRect(grown);
  out.area_px = cv::countNonZero(grown);
  return out;
}

}  // namespace pushview
