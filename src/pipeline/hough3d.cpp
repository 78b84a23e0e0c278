// Algorithm 1, the 3D extension of the Hough transform (see hough3d.hpp).
// Frames: *_cam in the camera frame; *_plane in the frame of the plane Pi
// after R_plane_cam (N onto z, so the plane is z' = 0 and its points are
// (x', y')); *_cell in cells of the in-plane raster.
#include "pipeline/hough3d.hpp"
#include "core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

namespace pushview {
namespace {

// A side of the in-plane raster is capped (a plane seen edge-on, or stray
// far points, would otherwise ask for a huge image); 1000 cells of 5 mm are
// 5 m, more than any branch in view.
constexpr int kMaxRasterCells = 1000;
// Empty cells around the points, so that Hough sees a line's end cells whole.
constexpr int kRasterPadCells = 2;
// Below this a cross product or a sine is treated as zero (parallel rays).
constexpr double kDegenerate = 1e-12;
// cv::fitLine's accuracy for the radius and the angle (OpenCV's suggested 0.01).
constexpr double kFitLineReps = 0.01, kFitLineAeps = 0.01;

// The 2D cross product w x d: with d unit, the signed distance of w from the
// line through the origin along d.
double cross2(const Eigen::Vector2d& w, const Eigen::Vector2d& d) { return w.x() * d.y() - w.y() * d.x(); }

double segment_length_px(const cv::Vec4i& l) { return std::hypot(l[2] - l[0], l[3] - l[1]); }

// The in-plane raster of Algorithm 1, line 8: cell (col, row) holds the
// points with (x', y') in [lo + (col - pad) cell, ...).
struct PlaneRaster {
  Eigen::Vector2d lo_plane;
  double cell_m = 0;
  cv::Mat image;

  Eigen::Vector2d cell_centre_plane(int col, int row) const {
    return Eigen::Vector2d((col - kRasterPadCells + 0.5) * cell_m + lo_plane.x(),
                           (row - kRasterPadCells + 0.5) * cell_m + lo_plane.y());
  }
};

PlaneRaster rasterise(const std::vector<Eigen::Vector2d>& pts_plane, double cell_m) {
  PlaneRaster r;
  r.cell_m = cell_m;
  Eigen::Vector2d lo_plane = pts_plane.front(), hi_plane = pts_plane.front();
  for (const auto& q_plane : pts_plane) lo_plane = lo_plane.cwiseMin(q_plane), hi_plane = hi_plane.cwiseMax(q_plane);
  r.lo_plane = lo_plane;
  // Cell counts clamped in double before the int cast: a NaN, or a huge
  // extent over a tiny cell_m, would make the conversion undefined.
  auto cells = [cell_m](double extent_m) {
    const double count = extent_m / cell_m;
    return count >= 0.0 && count < kMaxRasterCells ? static_cast<int>(count) : kMaxRasterCells;
  };
  const int cols = std::min(kMaxRasterCells, cells(hi_plane.x() - lo_plane.x()) + 1 + 2 * kRasterPadCells);
  const int rows = std::min(kMaxRasterCells, cells(hi_plane.y() - lo_plane.y()) + 1 + 2 * kRasterPadCells);
  r.image = cv::Mat::zeros(rows, cols, CV_8UC1);
  for (const auto& q_plane : pts_plane) {
    const int col = cells(q_plane.x() - lo_plane.x()) + kRasterPadCells;
    const int row = cells(q_plane.y() - lo_plane.y()) + kRasterPadCells;
    if (col >= 0 && col < cols && row >= 0 && row < rows) r.image.at<uchar>(row, col) = 255;
  }
  return r;
}

// A raster line refined on the points themselves (point and unit direction
// in the plane, extent [t_min, t_max] along it).
struct PlaneLine {
  Eigen::Vector2d origin_plane, dir_plane;
  double t_min = 0, t_max = 0;
};

// A raster line already refined: its middle within band_m of a refined
// line, parallel within merge_angle_rad and, with seen_within_extent,
// within that line's extent plus max_gap_m (Hough gives several raster
// lines per thick strip; a collinear piece beyond the extent is another
// piece of branch, refined on its own).
bool already_refined(const Eigen::Vector2d& mid_plane, const Eigen::Vector2d& dir_plane,
                     const std::vector<PlaneLine>& refined, double band_m, const Hough3DConfig& cfg) {
  const double cos_merge = std::cos(cfg.merge_angle_rad);
  for (const PlaneLine& k : refined) {
    const double t_mid = (mid_plane - k.origin_plane).dot(k.dir_plane);
    const bool within =
        !cfg.seen_within_extent || (t_mid >= k.t_min - cfg.max_gap_m && t_mid <= k.t_max + cfg.max_gap_m);
    if (within && std::abs(cross2(mid_plane - k.origin_plane, k.dir_plane)) < band_m &&
        std::abs(k.dir_plane.dot(dir_plane)) > cos_merge)
      return true;
  }
  return false;
}

// Refine a raster line on the points themselves: a least-squares line
// through the in-plane points near it, and its extent from them, so that
// neither the raster cell nor Hough's end points limit accuracy. nullopt:
// fewer than min_refine_points near it.
std::optional<PlaneLine> refine_on_points(const Eigen::Vector2d& q0_plane, const Eigen::Vector2d& q1_plane,
                                          const std::vector<Eigen::Vector2d>& pts_plane, double band_m,
                                          const Hough3DConfig& cfg) {
  const Eigen::Vector2d raster_dir_plane = (q1_plane - q0_plane).normalized();
  const double raster_len_m = (q1_plane - q0_plane).norm();
  std::vector<cv::Point2f> near_plane;
  for (const auto& q_plane : pts_plane) {
    const Eigen::Vector2d w_plane = q_plane - q0_plane;
    const double t_m = w_plane.dot(raster_dir_plane);
    if (t_m < -cfg.max_gap_m || t_m > raster_len_m + cfg.max_gap_m) continue;
    if (std::abs(cross2(w_plane, raster_dir_plane)) < band_m)
      near_plane.emplace_back(float(q_plane.x()), float(q_plane.y()));
  }
  if (near_plane.size() < static_cast<size_t>(std::max(2, cfg.min_refine_points))) return std::nullopt;
  cv::Vec4f fit;
  cv::fitLine(near_plane, fit, cv::DIST_L2, 0, kFitLineReps, kFitLineAeps);
  PlaneLine line{Eigen::Vector2d(fit[2], fit[3]), Eigen::Vector2d(fit[0], fit[1]), 1e9, -1e9};
  for (const auto& q : near_plane) {
    const double t_m = (Eigen::Vector2d(q.x, q.y) - line.origin_plane).dot(line.dir_plane);
    line.t_min = std::min(line.t_min, t_m), line.t_max = std::max(line.t_max, t_m);
  }
  return line;
}

// Lines 8-9 of Algorithm 1 once: the points' raster, its Hough, and each
// raster line not yet refined refined on the points (longest first, at most
// max_raster_lines refinements in all, counted in `refinements`).
void refine_raster_lines(const std::vector<Eigen::Vector2d>& pts_plane, const Hough3DConfig& cfg, double band_m,
                         std::vector<PlaneLine>& refined, int& refinements) {
  const PlaneRaster raster = rasterise(pts_plane, cfg.cell_m);
  std::vector<cv::Vec4i> lines_cell;
  cv::HoughLinesP(raster.image, lines_cell, 1.0, CV_PI / 180.0, cfg.threshold, cfg.min_length_m / cfg.cell_m,
                  cfg.max_gap_m / cfg.cell_m);
  std::sort(lines_cell.begin(), lines_cell.end(),
            [](const cv::Vec4i& l, const cv::Vec4i& m) { return segment_length_px(l) > segment_length_px(m); });
  for (const auto& l : lines_cell) {
    if (refinements >= cfg.max_raster_lines) break;
    const Eigen::Vector2d q0_plane = raster.cell_centre_plane(l[0], l[1]);
    const Eigen::Vector2d q1_plane = raster.cell_centre_plane(l[2], l[3]);
    if (already_refined(0.5 * (q0_plane + q1_plane), (q1_plane - q0_plane).normalized(), refined, band_m, cfg))
      continue;  // cheap; only refinements count
    ++refinements;
    if (auto line = refine_on_points(q0_plane, q1_plane, pts_plane, band_m, cfg)) refined.push_back(*line);
  }
}

// Removes the points that the lines refined[from..] explain: within band_m
// of one and within its extent plus max_gap_m.
void drop_explained_points(std::vector<Eigen::Vector2d>& pts_plane, const std::vector<PlaneLine>& refined, size_t from,
                           double band_m, double max_gap_m) {
  auto explained = [&](const Eigen::Vector2d& q_plane) {
    for (size_t i = from; i < refined.size(); ++i) {
      const PlaneLine& k = refined[i];
      const double t_m = (q_plane - k.origin_plane).dot(k.dir_plane);
      if (t_m >= k.t_min - max_gap_m && t_m <= k.t_max + max_gap_m &&
          std::abs(cross2(q_plane - k.origin_plane, k.dir_plane)) < band_m)
        return true;
    }
    return false;
  };
  pts_plane.erase(std::remove_if(pts_plane.begin(), pts_plane.end(), explained), pts_plane.end());
}

// The camera sees the front of the cylinder; the points kept lie at
// r cos(phi) in front of the axis, phi uniform in sin over the slab
// |N.p| < d_Pi, so their mean is k r in front with
// k = (asin(x)/x + sqrt(1 - x^2)) / 2, x = min(1, d_Pi / r). Both end points
// move back along their rays by k r.
void offset_to_axis(Segment3D& seg, double radius_px, const Intrinsics& K, double d_pi_m) {
  for (Eigen::Vector3d* p_cam : {&seg.p0_m, &seg.p1_m}) {
    const double radius_m = radius_px * p_cam->z() / K.fx;
    const double x = std::clamp(d_pi_m / std::max(radius_m, 1e-6), 1e-6, 1.0);
    const double k_front = 0.5 * (std::asin(x) / x + std::sqrt(1.0 - x * x));
    *p_cam += k_front * radius_m * p_cam->normalized();
  }
}

}  // namespace

BranchPoints branch_points(const cv::Mat& mask, const cv::Mat& depth_m, const Intrinsics& K, int stride) {
  BranchPoints pts;
  stride = std::max(stride, 1);
  const size_t n_expected = static_cast<size_t>(cv::countNonZero(mask)) / static_cast<size_t>(stride * stride) + 16;
  pts.uv.reserve(n_expected);
  pts.p_cam.reserve(n_expected);
  for (int v = 0; v < mask.rows; v += stride) {
    const uchar* mask_row = mask.ptr<uchar>(v);
    const float* z_row = depth_m.ptr<float>(v);
    for (int u = 0; u < mask.cols; u += stride)
      if (mask_row[u] && z_row[u] > 0) {
        pts.uv.emplace_back(float(u), float(v));
        pts.p_cam.push_back(backproject(K, u, v, z_row[u]));
      }
  }
  return pts;
}

Eigen::Matrix3d rotation_normal_to_z(const Eigen::Vector3d& n_cam) {
  // R(K, alpha), K = n x z (the axis turning n towards z), cos alpha = n.z.
  const Eigen::Vector3d z_cam = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis_cam = n_cam.cross(z_cam);
  const double sin_alpha = axis_cam.norm(), cos_alpha = n_cam.dot(z_cam);
  if (sin_alpha < kDegenerate)
    return cos_alpha > 0 ? Eigen::Matrix3d::Identity()
                         : Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  return Eigen::AngleAxisd(std::atan2(sin_alpha, cos_alpha), axis_cam / sin_alpha).toRotationMatrix();
}

std::vector<Segment3D> extend_segment_to_3d(const BranchSegment2D& s, const BranchPoints& pts, const Intrinsics& K,
                                            const Hough3DConfig& cfg, std::vector<Segment3D>* short_out) {
  std::vector<Segment3D> out;
  const Eigen::Vector3d ray0_cam = pixel_ray(K, s.seg.p0_px.x(), s.seg.p0_px.y());
  const Eigen::Vector3d ray1_cam = pixel_ray(K, s.seg.p1_px.x(), s.seg.p1_px.y());
  Eigen::Vector3d n_cam = ray0_cam.cross(ray1_cam);
  if (n_cam.norm() < kDegenerate) return out;
  n_cam.normalize();
  const Eigen::Vector2f a_px = s.seg.p0_px.cast<float>(), b_px = s.seg.p1_px.cast<float>();
  const float len_px = (b_px - a_px).norm();
  if (len_px < 1) return out;
  const Eigen::Vector2f dir_px = (b_px - a_px) / len_px;
  const float margin_px = static_cast<float>(cfg.extent_margin_px);
  const float margin_f_m = static_cast<float>(cfg.extent_margin_m * 0.5 * (K.fx + K.fy));  // margin_px = this / z

  // Line 6: the branch points near the plane and along the segment; line 7:
  // rotated onto z' = 0.
  const Eigen::Matrix3d R_plane_cam = rotation_normal_to_z(n_cam);
  std::vector<Eigen::Vector2d> pts_plane;
  for (size_t i = 0; i < pts.p_cam.size(); ++i) {
    const float t_px = (pts.uv[i] - a_px).dot(dir_px);
    const float m_px = margin_f_m > 0 ? margin_f_m / static_cast<float>(pts.p_cam[i].z()) : margin_px;
    if (t_px < -m_px || t_px > len_px + m_px) continue;
    if (std::abs(n_cam.dot(pts.p_cam[i])) >= cfg.d_pi_m) continue;
    pts_plane.push_back((R_plane_cam * pts.p_cam[i]).head<2>());
  }
  if (pts_plane.size() < static_cast<size_t>(cfg.threshold)) return out;

  // Lines 8-9, repeated on the points no line explains yet
  // (hough3d.raster_passes): the probabilistic Hough clears the pixels it
  // walks even when the walk is too short to be a line, so a short branch
  // piece beside a long one can vanish from the first pass.
  // Points this near a raster line belong to it: two cells, and at least the
  // configured band (a few branch radii).
  const double band_m = std::max(2.0 * cfg.cell_m, cfg.refine_band_m);
  std::vector<PlaneLine> refined;
  std::vector<Eigen::Vector2d> remaining_plane = std::move(pts_plane);
  int refinements = 0;
  for (int pass = 0; pass < std::max(1, cfg.raster_passes); ++pass) {
    if (remaining_plane.size() < static_cast<size_t>(cfg.threshold) || refinements >= cfg.max_raster_lines) break;
    const size_t before = refined.size();
    refine_raster_lines(remaining_plane, cfg, band_m, refined, refinements);
    if (refined.size() == before) break;
    drop_explained_points(remaining_plane, refined, before, band_m, cfg.max_gap_m);
  }
  // Shorter lines, for the caller's continuation test only: one more raster
  // Hough on the points no line explains, with the shorter minimum length,
  // so that the lines above stay as they were.
  std::vector<PlaneLine> short_refined;
  if (short_out && cfg.short_min_length_m > 0 && cfg.short_min_length_m < cfg.min_length_m &&
      remaining_plane.size() >= static_cast<size_t>(cfg.threshold)) {
    Hough3DConfig short_cfg = cfg;
    short_cfg.min_length_m = cfg.short_min_length_m;
    int short_refinements = 0;
    refine_raster_lines(remaining_plane, short_cfg, band_m, short_refined, short_refinements);
  }
  // Lines 10-11: back to metres in the plane frame, then R(K, -alpha).
  const Eigen::Matrix3d R_cam_plane = R_plane_cam.transpose();
  auto lift_lines = [&](const std::vector<PlaneLine>& lines, double min_length_m, std::vector<Segment3D>& into) {
    for (const PlaneLine& line : lines) {
      if (line.t_max - line.t_min < min_length_m) continue;
      auto lift = [&](double t_m) {
        const Eigen::Vector2d q_plane = line.origin_plane + t_m * line.dir_plane;
        return Eigen::Vector3d(R_cam_plane * Eigen::Vector3d(q_plane.x(), q_plane.y(), 0.0));
      };
      Segment3D seg{lift(line.t_min), lift(line.t_max), false};
      if (seg.p0_m.z() <= 0 || seg.p1_m.z() <= 0) continue;
      if (cfg.offset_to_axis && s.radius_px > 0) offset_to_axis(seg, s.radius_px, K, cfg.d_pi_m);
      into.push_back(seg);
    }
  };
  lift_lines(refined, cfg.min_length_m, out);
  if (short_out) lift_lines(short_refined, cfg.short_min_length_m, *short_out);
  return out;
}

namespace {

// Whether s lies on k's line: parallel within acos(cos_max), both its ends
// within max_offset_m of the line, and no more than max_gap_m beyond k's
// extent along it (overlapping counts). *t_lo and *t_hi get s's extent
// along k, from k.p0_m towards k.p1_m.
bool on_line_of(const Segment3D& s, const Segment3D& k, double cos_max, double max_offset_m, double max_gap_m,
                double* t_lo, double* t_hi) {
  const double len_k = length_m(k);
  const Eigen::Vector3d dir_k = (k.p1_m - k.p0_m) / len_k;
  if (std::abs(dir_k.dot((s.p1_m - s.p0_m).normalized())) < cos_max) return false;
  if (point_line_distance(s.p0_m, k.p0_m, dir_k) > max_offset_m || point_line_distance(s.p1_m, k.p0_m, dir_k) > max_offset_m)
    return false;
  const double t0 = (s.p0_m - k.p0_m).dot(dir_k), t1 = (s.p1_m - k.p0_m).dot(dir_k);
  *t_lo = std::min(t0, t1), *t_hi = std::max(t0, t1);
  return !(*t_hi < -max_gap_m || *t_lo > len_k + max_gap_m);
}

}  // namespace

std::vector<Segment3D> collinear_continuations(const std::vector<Segment3D>& short_lines,
                                               const std::vector<Segment3D>& lines, const Hough3DConfig& cfg) {
  std::vector<Segment3D> kept;
  const double cos_max = std::cos(cfg.short_max_angle_rad);
  for (const Segment3D& s : short_lines) {
    double t_lo = 0, t_hi = 0;
    for (const Segment3D& l : lines)
      if (length_m(l) > 0 && on_line_of(s, l, cos_max, cfg.short_max_offset_m, cfg.short_max_gap_m, &t_lo, &t_hi)) {
        kept.push_back(s);
        break;
      }
  }
  return kept;
}

std::vector<Segment3D> merge_similar_3d(std::vector<Segment3D> segs, const Hough3DConfig& cfg) {
  std::sort(segs.begin(), segs.end(),
            [](const Segment3D& a, const Segment3D& b) { return length_m(a) > length_m(b); });
  std::vector<Segment3D> kept;
  const double cos_merge = std::cos(cfg.merge_angle_rad);
  for (const auto& s : segs) {
    bool merged = false;
    for (auto& k : kept) {
      double t_lo = 0, t_hi = 0;
      if (!on_line_of(s, k, cos_merge, cfg.merge_dist_m, cfg.max_gap_m, &t_lo, &t_hi)) continue;  // not on its line, or apart along it
      const double len_k = length_m(k);
      const Eigen::Vector3d dir_k = (k.p1_m - k.p0_m) / len_k;
      const Eigen::Vector3d o_cam = k.p0_m;
      k.p0_m = o_cam + std::min(0.0, t_lo) * dir_k;
      k.p1_m = o_cam + std::max(len_k, t_hi) * dir_k;
      merged = true;
      break;
    }
    if (!merged) kept.push_back(s);
  }
  return kept;
}

std::vector<Segment3D> detect_segments_3d(const std::vector<BranchSegment2D>& segs2d, const cv::Mat& branch_mask,
                                          const cv::Mat& depth_m, const Intrinsics& K, const Hough3DConfig& cfg) {
  const BranchPoints pts = branch_points(branch_mask, depth_m, K, cfg.point_stride);
  std::vector<Segment3D> all, short_lines;
  for (const auto& s : segs2d) {
    auto found = extend_segment_to_3d(s, pts, K, cfg, &short_lines);
    all.insert(all.end(), found.begin(), found.end());
  }
  if (!short_lines.empty()) {
    // A short piece counts only as the continuation of a line of full
    // length: alone it is as likely an edge of a leaf or texture.
    const std::vector<Segment3D> long_lines = merge_similar_3d(all, cfg);
    for (const Segment3D& s : collinear_continuations(short_lines, long_lines, cfg)) all.push_back(s);
  }
  return merge_similar_3d(std::move(all), cfg);
}

}  // namespace pushview
