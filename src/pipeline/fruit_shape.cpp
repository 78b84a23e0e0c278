// Shape evidence: compactness and a depth sphere fit (see fruit_shape.hpp).
#include "pipeline/fruit_shape.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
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
  fit.readings = total;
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

double outline_solidity(const cv::Mat& mask_box) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask_box.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  double hull_area = 0;
  for (const auto& ct : contours) {
    std::vector<cv::Point> hull;
    cv::convexHull(ct, hull);
    hull_area += cv::contourArea(hull);
  }
  return hull_area > 0 ? std::min(1.0, cv::countNonZero(mask_box) / hull_area) : 0.0;
}

bool round_outline(const cv::Mat& mask_box, double min_solidity, double max_aspect) {
  if (mask_box.empty() || outline_solidity(mask_box) < min_solidity) return false;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask_box.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  if (largest == contours.end() || largest->size() < 5) return false;
  const cv::Size2f s = cv::minAreaRect(*largest).size;
  const double lo = std::min(s.width, s.height), hi = std::max(s.width, s.height);
  return lo > 0 && hi <= max_aspect * lo;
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
  ev.solidity = outline_solidity(mask(bbox));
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
  // A patch of readings on a fruit is as flat as any surface there: only
  // readings over most of the visible part can say flat.
  ev.flat = cfg.flat_sphere_vs_plane > 0 && ev.fit.readings >= cfg.flat_min_readings_share * area &&
            ev.fit.rms_m > cfg.flat_sphere_vs_plane * ev.fit.plane_rms_m;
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

namespace {

constexpr double kMinVotes = 8;  // fewer voting pixels are no evidence, whatever the disc
constexpr double kGridPerRadius = 4;  // voters per expected radius along a row (at least every pixel)
constexpr size_t kMaxExamined = 4;  // distinct centres examined per seed wanted
constexpr size_t kCellsPerSeed = 32;  // the fullest cells whose neighbourhoods are summed, per seed wanted

// The votes that fell in one cube: their pixel weight and the sums of their
// centres and normals.
struct VoteCell {
  double weight = 0;
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero(), normal_sum = Eigen::Vector3d::Zero();
  void add(const VoteCell& o) { weight += o.weight, centre_sum += o.centre_sum, normal_sum += o.normal_sum; }
};

constexpr long long kCellOffset = 1 << 20;  // 21 bits per axis: any cell of a frame in range is positive
long long cell_key(long long x, long long y, long long z) {
  return ((x + kCellOffset) << 42) | ((y + kCellOffset) << 21) | (z + kCellOffset);
}
Eigen::Vector3i cell_index(long long key) {
  return {static_cast<int>((key >> 42) - kCellOffset), static_cast<int>(((key >> 21) & 0x1FFFFF) - kCellOffset),
          static_cast<int>((key & 0x1FFFFF) - kCellOffset)};
}

// One pixel's vote: the centre one radius behind it along its normal, with
// the normal from the depth k pixels to either side (central differences
// where both sides lie on the surface, else one-sided ones, so that a fruit
// cut by leaves into narrow parts still votes). False when it cannot vote.
struct Voter {
  const cv::Mat& mask;
  const cv::Mat& depth_m;
  const Intrinsics& K;
  double R;
  Eigen::Vector3d point(int c, int r, double z) const {
    return {(c - K.cx) * z / K.fx, (r - K.cy) * z / K.fy, z};
  }
  bool on_surface(int c, int r, double z0, double& z) const {
    if (c < 0 || r < 0 || c >= mask.cols || r >= mask.rows || !mask.at<uchar>(r, c)) return false;
    z = depth_m.at<float>(r, c);
    return z > 0 && std::abs(z - z0) <= 0.6 * R;
  }
  bool tangent(int c, int r, double z, int dc, int dr, Eigen::Vector3d& t) const {
    double za = z, zb = z;
    const bool a = on_surface(c - dc, r - dr, z, za), b = on_surface(c + dc, r + dr, z, zb);
    if (!a && !b) return false;
    t = point(b ? c + dc : c, b ? r + dr : r, zb) - point(a ? c - dc : c, a ? r - dr : r, za);
    return true;
  }
  bool vote(int c, int r, double z, int k, Eigen::Vector3d& centre, Eigen::Vector3d& normal) const {
    Eigen::Vector3d tx, ty;
    if (!tangent(c, r, z, k, 0, tx) || !tangent(c, r, z, 0, k, ty)) return false;
    normal = tx.cross(ty);
    const double len = normal.norm();
    if (!(len > 0)) return false;
    normal /= len;
    const Eigen::Vector3d p = point(c, r, z);
    if (normal.dot(p) > 0) normal = -normal;  // towards the camera
    centre = p - R * normal;
    return true;
  }
};

}  // namespace

std::vector<SphereSeed> voted_sphere_seeds(const cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K,
                                           const FruitProfile& profile, const FruitShapeConfig& cfg) {
  const double R = 0.5 * profile.diameter_m;
  const double cell = cfg.vote_cell_radii * R;
  const Voter voter{mask, depth_m, K, R};
  auto disc_px = [&](double z) { return R * K.fx / z; };  // the expected radius in pixels at depth z
  auto baseline_px = [&](double r_px) { return std::max(1, static_cast<int>(std::lround(cfg.vote_baseline_radii * r_px))); };
  // Votes on a grid of about a quarter of the expected radius (at least every
  // pixel), each weighing the pixels it stands for.
  std::unordered_map<long long, VoteCell> cells;
  cells.reserve(static_cast<size_t>(cv::countNonZero(mask)) / 4 + 16);
  // The weight each pixel voted with. The check of a centre below casts its
  // disc's votes again: that is cheaper than keeping every pixel's vote
  // (a few dozen discs are checked, the whole window votes).
  cv::Mat voted = cv::Mat::zeros(mask.size(), CV_32FC1);
  for (int r = 0; r < mask.rows; ++r) {
    const uchar* m = mask.ptr<uchar>(r);
    const float* zr = depth_m.ptr<float>(r);
    for (int c = 0; c < mask.cols; ++c) {
      if (!m[c] || zr[c] <= 0) continue;
      const double r_px = disc_px(zr[c]);
      const int step = std::max(1, static_cast<int>(r_px / kGridPerRadius));
      if (r % step != 0 || c % step != 0) continue;
      Eigen::Vector3d centre, normal;
      if (!voter.vote(c, r, zr[c], baseline_px(r_px), centre, normal)) continue;
      const double w = double(step) * step;
      VoteCell& vc = cells[cell_key(static_cast<long long>(std::floor(centre.x() / cell)),
                                    static_cast<long long>(std::floor(centre.y() / cell)),
                                    static_cast<long long>(std::floor(centre.z() / cell)))];
      vc.weight += w, vc.centre_sum += w * centre, vc.normal_sum += w * normal;
      voted.at<float>(r, c) = static_cast<float>(w);
    }
  }
  // A centre is a cell with its 3x3x3 neighbours holding vote_min_disc_share
  // of the expected disc's pixels at its depth. A centre's fullest cell is
  // among the fullest cells of the frame, so only those are looked at.
  struct Peak {
    long long key;
    VoteCell votes;
    Eigen::Vector3d centre;
  };
  std::vector<std::pair<double, long long>> fullest;
  fullest.reserve(cells.size());
  for (const auto& [key, vc] : cells) fullest.emplace_back(vc.weight, key);
  const size_t looked_at = std::min(fullest.size(), kCellsPerSeed * static_cast<size_t>(std::max(1, cfg.seed_max)));
  std::partial_sort(fullest.begin(), fullest.begin() + static_cast<long>(looked_at), fullest.end(),
                    [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  std::vector<Peak> peaks;
  for (size_t i = 0; i < looked_at; ++i) {
    const long long key = fullest[i].second;
    const Eigen::Vector3i x = cell_index(key);
    VoteCell sum;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(cell_key(x.x() + dx, x.y() + dy, x.z() + dz));
          if (it != cells.end()) sum.add(it->second);
        }
    const Eigen::Vector3d centre = sum.centre_sum / sum.weight;
    const double zf = centre.z() - R;
    if (zf <= 0 || sum.weight < std::max(kMinVotes, cfg.vote_min_disc_share * CV_PI * disc_px(zf) * disc_px(zf)))
      continue;
    peaks.push_back({key, sum, centre});
  }
  // The most votes first: a near fruit's many consistent votes are more
  // evidence than a far surface's few, whatever their share of its disc.
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) {
    return a.votes.weight != b.votes.weight ? a.votes.weight > b.votes.weight : a.key < b.key;
  });
  const double rho_lo = cfg.vote_radius_lo * 0.5 * profile.min_diameter_m;
  const double rho_hi = cfg.vote_radius_hi * 0.5 * profile.max_diameter_m;
  std::vector<SphereSeed> kept;
  std::vector<Eigen::Vector3d> seen;  // centres taken or refuted: their neighbours are the same surface
  for (const Peak& pk : peaks) {
    // At most a few times seed_max distinct centres are examined: the
    // weaker ones hold fewer votes than any fruit worth a seed.
    if (static_cast<int>(kept.size()) >= cfg.seed_max || seen.size() >= kMaxExamined * static_cast<size_t>(cfg.seed_max)) break;
    bool near = false;
    for (const auto& q : seen) near |= (q - pk.centre).norm() < 1.2 * R;
    if (near) continue;
    seen.push_back(pk.centre);
    // Its voters must face different ways (a plane's normals agree).
    if (pk.votes.normal_sum.norm() > cfg.vote_max_normal_coherence * pk.votes.weight) continue;
    // And they must have cast a share of the votes from its disc (noise on
    // a far surface or a leaf's fold puts a few votes anywhere).
    const double z_front = pk.centre.z() - R;
    const double r_px = disc_px(z_front);
    const double u = pk.centre.x() * K.fx / pk.centre.z() + K.cx, v = pk.centre.y() * K.fy / pk.centre.z() + K.cy;
    const cv::Rect box = cv::Rect(static_cast<int>(std::floor(u - r_px)), static_cast<int>(std::floor(v - r_px)),
                                  static_cast<int>(2 * r_px) + 2, static_cast<int>(2 * r_px) + 2) &
                         cv::Rect(0, 0, mask.cols, mask.rows);
    // Its voters (the disc's pixels whose vote fell within it) as a sphere
    // of unknown radius: p = C + rho n, so rho = Cov(p, n) / Var(n). A
    // fruit's lies in its plausible range; a leaf's normals barely vary and
    // its rho is noise.
    double in_disc = 0, w_sum = 0, nn = 0, pn = 0;
    Eigen::Vector3d p_sum = Eigen::Vector3d::Zero(), n_sum = Eigen::Vector3d::Zero();
    for (int r = box.y; r < box.y + box.height; ++r)
      for (int c = box.x; c < box.x + box.width; ++c) {
        const double du = c - u, dv = r - v, z = depth_m.at<float>(r, c);
        const double w = voted.at<float>(r, c);
        if (w <= 0 || du * du + dv * dv > r_px * r_px || z < z_front - 0.3 * R || z > z_front + R) continue;
        in_disc += w;
        Eigen::Vector3d centre, normal;
        if (!voter.vote(c, r, z, baseline_px(disc_px(z)), centre, normal) || (centre - pk.centre).norm() > 1.5 * cell) continue;
        const Eigen::Vector3d p = voter.point(c, r, z);
        w_sum += w, p_sum += w * p, n_sum += w * normal;
        nn += w * normal.squaredNorm(), pn += w * p.dot(normal);
      }
    if (w_sum < cfg.vote_min_purity * in_disc || w_sum <= 0) continue;
    const Eigen::Vector3d p_mean = p_sum / w_sum, n_mean = n_sum / w_sum;
    const double var_n = nn / w_sum - n_mean.squaredNorm(), cov_pn = pn / w_sum - p_mean.dot(n_mean);
    const double rho = var_n > 1e-9 ? cov_pn / var_n : 0.0;
    if (rho < rho_lo || rho > rho_hi) continue;
    const int ui = static_cast<int>(std::lround(u)), vi = static_cast<int>(std::lround(v));
    if (ui < 0 || vi < 0 || ui >= mask.cols || vi >= mask.rows) continue;
    kept.push_back({cv::Point(ui, vi), z_front, r_px, pk.votes.weight / (CV_PI * r_px * r_px)});
  }
  return kept;
}

}  // namespace pushview
