// A fruit at a requested pixel from the depth alone: RANSAC on a sphere of a
// plausible fruit radius (see fruit_at_pixel.hpp; docs/method.md, "A fruit
// found at the named pixel").
#include "pipeline/fruit_at_pixel.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "pipeline/fruit_shape.hpp"

namespace pushview {
namespace {

constexpr unsigned kSeed = 20261215;  // fixed: the same frame gives the same fruit
constexpr int kMinPoints = 20;        // readings needed before a sphere is tried
constexpr int kMaxHypotheses = 6;     // distinct spheres judged, the most inliers among them
constexpr double kCoreRadii = 0.8;    // the free-space test's share of the silhouette
constexpr uchar kNone = 0, kReading = 1, kColoured = 2;  // a sample cell's state

struct Sphere {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = 0;
};

struct Search {
  std::vector<FruitType> types;
  bool type_requested = false;  // an apple's yellow window counts (ripe_profiles)
  double r_lo = 0, r_hi = 0;  // plausible radii, widened by 10 %
};

Search search_for(const FruitSegmentationConfig& cfg, std::optional<FruitType> type) {
  Search s;
  s.types = type ? std::vector<FruitType>{*type}
                 : std::vector<FruitType>{FruitType::Apple, FruitType::Lemon, FruitType::Orange};
  s.type_requested = type.has_value();
  const auto [d_lo, d_hi] = plausible_diameters(cfg, type);
  s.r_lo = 0.45 * d_lo, s.r_hi = 0.55 * d_hi;
  return s;
}

// A profile's whole window (not the histogram's band): the colour search
// found nothing, so any pixel a fruit of these types could show counts.
HueBand window_of(const FruitProfile& p) { return {p.hue_lo, p.hue_hi, p.sat_min, p.val_min}; }

cv::Mat colour_windows(const cv::Mat& hsv, const FruitSegmentationConfig& cfg, const std::vector<FruitType>& types,
                       bool type_requested) {
  cv::Mat m = cv::Mat::zeros(hsv.size(), CV_8UC1);
  for (FruitType t : types) {
    for (const FruitProfile* p : ripe_profiles(cfg, t, type_requested)) m |= band_mask(hsv, window_of(*p));
    m |= band_mask(hsv, window_of(green_profile_for(cfg, t)));
  }
  return m;
}

// On the sphere's camera-facing side: the centre lies beyond the point.
bool facing(const Sphere& s, const Eigen::Vector3d& p) { return (s.c - p).dot(p) > 0; }

class SphereSearch {
 public:
  SphereSearch(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K, const FruitSegmentationConfig& cfg,
               const Search& search, const cv::Point& px, const cv::Rect& win)
      : depth_(depth_m), K_(K), rc_(cfg.request_sphere), s_(search), px_(px), win_(win) {
    // Only the window is ever read: the masks are filled there alone.
    valid_ = cv::Mat::zeros(depth_m.size(), CV_8UC1);
    cv::Mat in_range = (depth_m(win) > cfg.min_depth_m) & (depth_m(win) < cfg.max_depth_m);
    in_range.copyTo(valid_(win));
    colour_ = cv::Mat::zeros(hsv.size(), CV_8UC1);
    cv::Mat coloured = colour_windows(hsv(win), cfg, search.types, search.type_requested) & in_range;
    coloured.copyTo(colour_(win));
  }

  // The window's readings on a grid of `stride` px (at most about
  // max_points of them), cell by cell: none, a reading, or a fruit-coloured one.
  struct Samples {
    int stride = 1, cols = 0, rows = 0;
    cv::Point origin;
    std::vector<Eigen::Vector3d> p;
    std::vector<uchar> state;
    std::vector<int> coloured;  // cells holding a fruit-coloured reading
    cv::Point pixel(int cell) const { return origin + stride * cv::Point(cell % cols, cell / cols); }
    // The cells whose pixels lie in `box` (image pixels).
    cv::Rect cells_within(const cv::Rect& box, const cv::Rect& win) const {
      const cv::Rect b = box & win;
      if (b.area() <= 0) return {};
      const int x0 = (b.x - origin.x + stride - 1) / stride, y0 = (b.y - origin.y + stride - 1) / stride;
      const int x1 = std::min(cols, (b.x + b.width - 1 - origin.x) / stride + 1);
      const int y1 = std::min(rows, (b.y + b.height - 1 - origin.y) / stride + 1);
      return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
    }
  };

  Samples samples() const {
    Samples sm;
    const int n = cv::countNonZero(valid_(win_));
    sm.stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(double(n) / std::max(1, rc_.max_points)))));
    sm.origin = win_.tl();
    sm.cols = (win_.width + sm.stride - 1) / sm.stride, sm.rows = (win_.height + sm.stride - 1) / sm.stride;
    sm.p.resize(size_t(sm.cols) * size_t(sm.rows));
    sm.state.assign(sm.p.size(), kNone);
    for (int gr = 0; gr < sm.rows; ++gr)
      for (int gc = 0; gc < sm.cols; ++gc) {
        const int r = win_.y + gr * sm.stride, c = win_.x + gc * sm.stride;
        if (!valid_.at<uchar>(r, c)) continue;
        const size_t j = size_t(gr * sm.cols + gc);
        sm.p[j] = backproject(K_, c, r, depth_.at<float>(r, c));
        sm.state[j] = colour_.at<uchar>(r, c) ? kColoured : kReading;
        if (sm.state[j] == kColoured) sm.coloured.push_back(static_cast<int>(j));
      }
    return sm;
  }

  // The image box of the cone from the camera around a sphere grown by the
  // largest tolerance: every reading on the sphere or behind it lies in it.
  // Sixteen rays on the cone, a twentieth wider (the polygon lies inside
  // the cone's elliptic image), and a pixel of margin.
  cv::Rect cone_box(const Sphere& s) const {
    const double z_far = s.c.norm() + s.r;
    const double reach = s.r + rc_.inlier_m + rc_.inlier_per_m2 * z_far * z_far;
    const double dist = s.c.norm();
    if (reach >= 0.95 * dist) return win_;  // the camera is nearly inside it
    const double alpha = 1.05 * std::asin(reach / dist);
    const Eigen::Vector3d axis = s.c / dist;
    const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
    for (int k = 0; k < 16; ++k) {
      const double phi = 2 * CV_PI * k / 16;
      const Eigen::Vector3d d = std::cos(alpha) * axis + std::sin(alpha) * (std::cos(phi) * e1 + std::sin(phi) * e2);
      if (d.z() <= 1e-6) return win_;
      const Eigen::Vector2d q = project_px(K_, d);
      u0 = std::min(u0, q.x()), v0 = std::min(v0, q.y()), u1 = std::max(u1, q.x()), v1 = std::max(v1, q.y());
    }
    const cv::Rect& all = win_;
    auto clampi = [&](double x, int lo, int hi) { return static_cast<int>(std::clamp(x, double(lo), double(hi))); };
    const int x0 = clampi(std::floor(u0) - 1, all.x, all.x + all.width), x1 = clampi(std::ceil(u1) + 2, all.x, all.x + all.width);
    const int y0 = clampi(std::floor(v0) - 1, all.y, all.y + all.height), y1 = clampi(std::ceil(v1) + 2, all.y, all.y + all.height);
    return {x0, y0, x1 - x0, y1 - y0};
  }

  // RANSAC hypotheses that pass the plausibility checks, best first (the
  // readings on the sphere less those behind it), at most kMaxHypotheses
  // with centres apart by half a radius. A hypothesis is one fruit-coloured
  // reading, its surface normal and a radius: the centre lies a radius
  // behind the surface along the normal. Four-point spheres through a
  // noisy cap of a few centimetres are too unstable to find a fruit.
  std::vector<Sphere> ransac() const {
    const Samples sm = samples();
    if (static_cast<int>(sm.coloured.size()) < kMinPoints) return {};
    const int n_radii = std::max(2, rc_.radii);  // radii tried per reading, r_lo to r_hi
    std::mt19937 rng(kSeed);
    std::uniform_int_distribution<size_t> pick(0, sm.coloured.size() - 1);
    std::vector<std::pair<int, Sphere>> scored;
    for (int it = 0; it < rc_.iterations; ++it) {
      const int i = sm.coloured[pick(rng)];
      const Eigen::Vector3d& p_i = sm.p[size_t(i)];
      const std::optional<Eigen::Vector3d> normal = normal_at(sm.pixel(i), p_i);
      if (!normal) continue;
      for (int k = 0; k < n_radii; ++k) {
        const double radius = s_.r_lo + (s_.r_hi - s_.r_lo) * k / (n_radii - 1);
        const Sphere s{p_i - radius * *normal, radius};
        if (!plausible(s)) continue;
        // Only the samples whose rays pass near the sphere can be on it or
        // behind it: those within the image of its cone.
        const cv::Rect cells = sm.cells_within(cone_box(s), win_);
        int count = 0;
        for (int r = cells.y; r < cells.y + cells.height; ++r)
          for (int c = cells.x; c < cells.x + cells.width; ++c) {
            const size_t j = size_t(r * sm.cols + c);
            if (sm.state[j] == kColoured && on_sphere(s, sm.p[j])) ++count;
          }
        if (count < kMinPoints) continue;
        // A sphere there would hide what lies behind it: readings behind
        // its surface refute it (a cap through leaves in front of a fruit).
        for (int r = cells.y; r < cells.y + cells.height; ++r)
          for (int c = cells.x; c < cells.x + cells.width; ++c) {
            const size_t j = size_t(r * sm.cols + c);
            if (sm.state[j] != kNone && behind(s, sm.p[j])) --count;
          }
        if (count >= kMinPoints) scored.emplace_back(count, s);
      }
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<Sphere> out;
    for (const auto& [count, s] : scored) {
      bool near = false;
      for (const Sphere& o : out) near = near || (o.c - s.c).norm() < 0.5 * std::min(o.r, s.r);
      if (!near) out.push_back(s);
      if (static_cast<int>(out.size()) >= kMaxHypotheses) break;
    }
    return out;
  }

  // The readings of the window on the sphere, within its projected disc:
  // those of fruit colour (the mask), and how many of any colour.
  cv::Mat mask_on(const Sphere& s, int* any_colour = nullptr) const {
    cv::Mat m = cv::Mat::zeros(depth_.size(), CV_8UC1);
    const Eigen::Vector2d c_px = project_px(K_, s.c);
    const double r_px = s.r * K_.fx / s.c.z();
    int any = 0;
    const cv::Rect box = cone_box(s);  // no reading on the sphere lies outside
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c) {
        if (!valid_.at<uchar>(r, c) || std::hypot(c - c_px.x(), r - c_px.y()) > r_px) continue;
        if (!on_sphere(s, backproject(K_, c, r, depth_.at<float>(r, c)))) continue;
        ++any;
        if (colour_.at<uchar>(r, c)) m.at<uchar>(r, c) = 255;
      }
    if (any_colour) *any_colour = any;
    return m;
  }

  // Share of the readings inside the sphere's projected disc that lie
  // behind its surface (see `behind`).
  double behind_share(const Sphere& s) const {
    int inside = 0, hidden = 0;
    const cv::Rect box = cone_box(s);  // no ray through the core passes outside
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c) {
        if (!valid_.at<uchar>(r, c)) continue;
        const RayTest t = ray_test(s, backproject(K_, c, r, depth_.at<float>(r, c)));
        inside += t.core ? 1 : 0;
        hidden += t.behind ? 1 : 0;
      }
    return inside > 0 ? double(hidden) / inside : 1.0;
  }

  double max_radius() const { return s_.r_hi; }

  // A radius a fruit can have, and a projected disc that holds the pixel.
  bool plausible(const Sphere& s) const {
    if (s.r < s_.r_lo || s.r > s_.r_hi || s.c.z() <= s.r) return false;
    const Eigen::Vector2d c_px = project_px(K_, s.c);
    return std::hypot(c_px.x() - px_.x, c_px.y() - px_.y) <= s.r * K_.fx / s.c.z();
  }

 private:
  double tolerance(const Eigen::Vector3d& p) const { return rc_.inlier_m + rc_.inlier_per_m2 * p.z() * p.z(); }

  bool on_sphere(const Sphere& s, const Eigen::Vector3d& p) const {
    return std::abs((p - s.c).norm() - s.r) <= tolerance(p) && facing(s, p);
  }

  // Whether a reading's ray passes through the inner kCoreRadii of the
  // sphere's silhouette (its rim blurs into the background in a real
  // sensor), and if so whether the reading lies farther than the sphere's
  // front surface on that ray by twice the tolerance (the sensor's noise
  // on both).
  struct RayTest {
    bool core = false, behind = false;
  };
  RayTest ray_test(const Sphere& s, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p.normalized();
    const double along = d.dot(s.c);
    RayTest t;
    t.core = (s.c - along * d).norm() <= kCoreRadii * s.r && along > 0;
    if (!t.core) return t;
    const double front = along - std::sqrt(std::max(0.0, along * along - (s.c.squaredNorm() - s.r * s.r)));
    t.behind = p.norm() > front + 2 * tolerance(p);
    return t;
  }

  bool behind(const Sphere& s, const Eigen::Vector3d& p) const { return ray_test(s, p).behind; }

  // The surface normal at a reading, towards the camera, from the
  // readings a fifth of the smallest fruit radius to each side (all four
  // on one surface: within that distance plus the tolerance in depth).
  std::optional<Eigen::Vector3d> normal_at(const cv::Point& q, const Eigen::Vector3d& p) const {
    const int k = std::max(2, static_cast<int>(std::lround(0.2 * s_.r_lo * K_.fx / p.z())));
    Eigen::Vector3d side[4];
    const cv::Point steps[4] = {{k, 0}, {-k, 0}, {0, k}, {0, -k}};
    const double reach = 0.2 * s_.r_lo * 2 + tolerance(p);
    for (int j = 0; j < 4; ++j) {
      const cv::Point t = q + steps[j];
      if (!win_.contains(t) || !valid_.at<uchar>(t)) return std::nullopt;
      side[j] = backproject(K_, t.x, t.y, depth_.at<float>(t));
      if (std::abs(side[j].z() - p.z()) > reach) return std::nullopt;
    }
    Eigen::Vector3d nrm = (side[0] - side[1]).cross(side[2] - side[3]);
    if (!(nrm.norm() > 0)) return std::nullopt;
    nrm.normalize();
    if (nrm.dot(p) > 0) nrm = -nrm;
    return nrm;
  }

  const cv::Mat& depth_;
  const Intrinsics& K_;
  const RequestSphereConfig& rc_;
  const Search& s_;
  cv::Point px_;
  cv::Rect win_;
  cv::Mat valid_;   // readings in the fruit depth range
  cv::Mat colour_;  // window pixels in a fruit window with a reading in the depth range
};

struct Found {
  Sphere sphere;
  cv::Mat mask;         // its fruit-coloured readings
  int any_colour = 0;   // its readings of any colour
};

// A sphere's radius in the image, in pixels (at its centre's depth).
double radius_px(const Intrinsics& K, const Sphere& s) { return s.r * K.fx / s.c.z(); }

// The projected centre of a sphere, in image pixels.
Eigen::Vector2d centre_px(const Intrinsics& K, const Sphere& s) { return project_px(K, s.c); }

Found readings_on(const SphereSearch& finder, const Sphere& s) {
  Found f{s, cv::Mat(), 0};
  f.mask = finder.mask_on(s, &f.any_colour);
  return f;
}

// A hypothesis refined by least squares on its readings (kept when still a
// plausible fruit), then accepted when the fit's radius is no larger than a
// fruit's (a ball), its fruit-coloured readings cover min_support_disc of
// its disc and min_colour_share of its readings, it fits them better than a
// plane (a leaf) and few readings lie behind it.
std::optional<Found> judge(const SphereSearch& finder, const Sphere& s, const cv::Mat& depth_m, const Intrinsics& K,
                           const cv::Rect& win, const RequestSphereConfig& rc) {
  Found f = readings_on(finder, s);
  SphereFit fit = fit_depth_sphere(f.mask, depth_m, win, K);
  if (fit.valid) {
    const Sphere refined{fit.center_m, fit.radius_m};
    if (finder.plausible(refined)) {
      Found g = readings_on(finder, refined);
      const SphereFit again = fit_depth_sphere(g.mask, depth_m, win, K);
      if (again.valid) f = std::move(g), fit = again;
    }
  }
  if (!fit.valid || fit.radius_m > finder.max_radius()) return std::nullopt;
  const double r_px = radius_px(K, f.sphere);
  const double area = cv::countNonZero(f.mask);
  if (area < rc.min_support_disc * CV_PI * r_px * r_px) return std::nullopt;
  // A fruit's surface is of fruit colour, not a bark or trunk surface with
  // a few pixels that happen to pass a window.
  if (area < rc.min_colour_share * f.any_colour) return std::nullopt;
  if (fit.rms_m > rc.max_rms_vs_plane * fit.plane_rms_m) return std::nullopt;
  if (finder.behind_share(f.sphere) > rc.max_behind_share) return std::nullopt;
  return f;
}

// How far the sphere's projected centre lies from pixel `px`, in its
// projected radii.
double centre_offset(const Intrinsics& K, const Sphere& s, const cv::Point2d& px) {
  const Eigen::Vector2d c = centre_px(K, s);
  return std::hypot(c.x() - px.x, c.y() - px.y) / radius_px(K, s);
}

// Share of a sphere's projected disc that its fruit-coloured readings cover.
double disc_share(const Found& f, const Intrinsics& K) {
  const double r_px = radius_px(K, f.sphere);
  return cv::countNonZero(f.mask) / (CV_PI * r_px * r_px);
}

// Whether `larger` explains the readings of `f` and more: a radius at least
// a tenth larger, nine tenths of f's readings among its own, and its disc
// covered at least four fifths as well (a sphere grown over a neighbour or
// the background covers its disc far less).
bool explains_more(const Found& larger, const Found& f, const Intrinsics& K) {
  if (larger.sphere.r < 1.1 * f.sphere.r) return false;
  const int kept = cv::countNonZero(larger.mask & f.mask);
  return kept >= 0.9 * cv::countNonZero(f.mask) && disc_share(larger, K) >= 0.8 * disc_share(f, K);
}

// The first hypothesis judge() accepts. In the nearest-centred order, the
// later ones centred on the same place (concentric_radii of its projected
// radius) are judged too, and one that explains its readings and more
// replaces it: a sphere smaller than the fruit fits the central cap of
// its front, and may lie nearer the pixel by a fraction of a radius.
std::optional<Found> first_accepted(const std::vector<Sphere>& hypotheses, const SphereSearch& finder,
                                    const cv::Mat& depth_m, const Intrinsics& K, const cv::Rect& win,
                                    const RequestSphereConfig& rc) {
  std::optional<Found> best;
  Eigen::Vector2d first_c;
  double reach_px = 0;
  for (const Sphere& s : hypotheses) {
    if (best) {
      if (!rc.nearest_centre || rc.concentric_radii <= 0) break;
      if ((centre_px(K, s) - first_c).norm() > reach_px) continue;
    }
    std::optional<Found> f = judge(finder, s, depth_m, K, win, rc);
    if (!f) continue;
    if (!best) {
      first_c = centre_px(K, f->sphere);
      reach_px = rc.concentric_radii * radius_px(K, f->sphere);
      best = std::move(f);
    } else if (explains_more(*f, *best, K)) {
      best = std::move(f);
    }
  }
  return best;
}

// The type whose windows hold most of the mask's pixels, and whether that
// type's ripe windows hold most of them (else the type is a guess: the
// green windows of the types overlap).
std::pair<FruitType, bool> type_by_colour(const cv::Mat& hsv, const cv::Mat& mask, const FruitSegmentationConfig& cfg,
                                          const std::vector<FruitType>& types) {
  FruitType best = types.front();
  int best_count = -1;
  for (FruitType t : types) {
    const int count = cv::countNonZero(colour_windows(hsv, cfg, {t}, false) & mask);
    if (count > best_count) best = t, best_count = count;
  }
  cv::Mat ripe = cv::Mat::zeros(hsv.size(), CV_8UC1);
  for (const FruitProfile* p : ripe_profiles(cfg, best, false)) ripe |= band_mask(hsv, window_of(*p));
  return {best, 2 * cv::countNonZero(ripe & mask) > cv::countNonZero(mask)};
}

}  // namespace

std::optional<FruitBlob> fruit_sphere_at(const cv::Mat& hsv, const cv::Mat& depth_m, const Intrinsics& K,
                                         const FruitSegmentationConfig& cfg, std::optional<FruitType> type,
                                         const cv::Point2d& px) {
  const RequestSphereConfig& rc = cfg.request_sphere;
  const cv::Point p(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)));
  const cv::Rect img(0, 0, hsv.cols, hsv.rows);
  if (!rc.enabled || !img.contains(p)) return std::nullopt;
  const std::optional<double> z = depth_near(depth_m, K, p, cfg);
  if (!z) return std::nullopt;
  const Search search = search_for(cfg, type);
  // Clamped before the cast: a huge window_radii must not overflow an int.
  const double want = std::ceil(rc.window_radii * search.r_hi * K.fx / *z);
  const int half = static_cast<int>(std::clamp(want, 1.0, double(std::max(hsv.cols, hsv.rows))));
  const cv::Rect win = cv::Rect(p.x - half, p.y - half, 2 * half + 1, 2 * half + 1) & img;
  const SphereSearch finder(hsv, depth_m, K, cfg, search, p, win);
  // The hypotheses centred nearest the pixel are judged first: in a cluster
  // the neighbour behind or in front of the named fruit, whose disc also
  // holds the pixel, often has more readings on it
  // (RequestSphereConfig::nearest_centre).
  std::vector<Sphere> hypotheses = finder.ransac();
  if (rc.nearest_centre)
    std::stable_sort(hypotheses.begin(), hypotheses.end(), [&](const Sphere& a, const Sphere& b) {
      return centre_offset(K, a, px) < centre_offset(K, b, px);
    });
  std::optional<Found> found = first_accepted(hypotheses, finder, depth_m, K, win, rc);
  if (!found) return std::nullopt;

  FruitBlob b;
  b.mask = found->mask;
  measure_blob(b, win, depth_m, cfg);
  if (type) {
    b.type = *type;
  } else {
    std::tie(b.type, b.type_known) = type_by_colour(hsv(b.bbox), b.mask(b.bbox), cfg, search.types);
  }
  b.band = window_of(profile_for(cfg, b.type));
  b.score = b.area_px;
  return b;
}

FruitSegmentationConfig centre_sphere_config(const FruitSegmentationConfig& fruit, const TargetChoiceConfig& target) {
  FruitSegmentationConfig c = fruit;
  c.request_sphere.min_support_disc = target.centre_sphere_min_support_disc;
  c.request_sphere.max_points = target.centre_sphere_max_points;
  c.request_sphere.nearest_centre = target.centre_sphere_nearest_centre;
  c.request_sphere.max_rms_vs_plane = target.centre_sphere_max_rms_vs_plane;
  return c;
}

}  // namespace pushview
