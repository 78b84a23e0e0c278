// The depth check of 3D branch lines (see line_support.hpp).
#include "pipeline/line_support.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pushview {
namespace {

// The median valid depth around (u, v): the one pixel for half_px <= 0,
// else nine readings on a 3 x 3 grid spanning the square of half side
// half_px, when at least half of them have a reading; 0 otherwise (outside
// the image, the sky, or a surface the sensor mostly misses). Nine reads,
// not the whole square: this runs for every sample of every line.
float depth_around(const cv::Mat& depth_m, double u, double v, int half_px) {
  const long iu = std::lround(u), iv = std::lround(v);
  const long step = std::max(half_px, 0), reach = step > 0 ? 1 : 0;
  float zs[9];
  int n = 0, valid = 0;
  for (long dy = -reach; dy <= reach; ++dy)
    for (long dx = -reach; dx <= reach; ++dx) {
      ++n;
      const long x = iu + dx * step, y = iv + dy * step;
      if (x < 0 || y < 0 || x >= depth_m.cols || y >= depth_m.rows) continue;
      const float z = depth_m.at<float>(static_cast<int>(y), static_cast<int>(x));
      if (z > 0) zs[valid++] = z;
    }
  if (valid == 0 || 2 * valid < n) return 0.f;
  std::nth_element(zs, zs + valid / 2, zs + valid);
  return zs[valid / 2];
}

// A side without a reading, probed further out along the normal (at
// 1 + k * probe_step times its offset, k = 1..probes): a dropout on the
// surface the line lies on (a dark trunk) when at least min_readings probes
// read a depth and all of them lie within margin_m of z_line; not the sky,
// a far surface behind a branch, or a leaf beside it with the sky beyond
// (docs/method.md, "Lines that stand out").
bool hole_on_line_surface(const cv::Mat& depth_m, const Eigen::Vector2d& uv, const Eigen::Vector2d& side_px,
                          int half_px, double z_line, double margin_m, const LineSupportConfig& cfg) {
  int readings = 0;
  for (int k = 1; k <= cfg.dropout_probes; ++k) {
    const Eigen::Vector2d q = uv + (1.0 + k * cfg.dropout_probe_step) * side_px;
    const float z = depth_around(depth_m, q.x(), q.y(), half_px);
    if (!(z > 0)) continue;
    if (std::abs(z - z_line) > margin_m) return false;
    ++readings;
  }
  return readings >= std::max(1, cfg.dropout_min_readings);
}

// Both sides of image point uv, s_px along the unit normal n_img, lie off
// the surface the line is on: behind z_line by margin_m or without a
// reading, or (nearer_counts) one of them in front of it by margin_m while
// the other reads behind it (docs/method.md, "Lines that stand out"). Each
// side reads the median depth over a small square (half_px): on a dim or
// dark surface the sensor drops single readings, and a hole beside the line
// is not what lies behind it. A hole that is a dropout on the line's own
// surface (hole_on_line_surface) fails unless the other side reads behind.
bool both_sides_off_surface(const cv::Mat& depth_m, const Eigen::Vector2d& uv, const Eigen::Vector2d& n_img,
                            double s_px, int half_px, double z_line, double margin_m, const LineSupportConfig& cfg) {
  int in_front = 0, behind = 0, holes = 0;
  Eigen::Vector2d hole_sides[2];
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector2d side_px = sign * s_px * n_img;
    const Eigen::Vector2d q = uv + side_px;
    const float z = depth_around(depth_m, q.x(), q.y(), half_px);
    if (!(z > 0)) {
      hole_sides[holes++] = side_px;
      continue;
    }
    if (z > z_line + margin_m) {
      ++behind;
      continue;
    }
    if (!cfg.nearer_side_counts || z >= z_line - margin_m) return false;
    ++in_front;
  }
  // The holes are probed only when no side reads behind: a side behind
  // carries the sample whatever the hole is.
  if (behind == 0)
    for (int h = 0; h < holes; ++h)
      if (hole_on_line_surface(depth_m, uv, hole_sides[h], half_px, z_line, margin_m, cfg)) return false;
  // Something in front on one side: the other must read behind the line (a
  // hole there is no evidence, and a surface seen between two nearer things
  // is seen through a gap).
  return in_front == 0 || (in_front == 1 && behind == 1);
}

}  // namespace

double line_sample_step_m(double configured_m) { return configured_m > 0 ? std::max(configured_m, 0.001) : 0.01; }

double line_stand_out_share(const Segment3D& line, const cv::Mat& depth_m, const Intrinsics& K,
                            const LineSupportConfig& cfg) {
  const Eigen::Vector3d d_cam = line.p1_m - line.p0_m;
  const double length_m = d_cam.norm();
  if (!(length_m > 0) || line.p0_m.z() <= 0 || line.p1_m.z() <= 0) return -1;
  const Eigen::Vector2d dir_img = project_px(K, line.p1_m) - project_px(K, line.p0_m);
  if (dir_img.norm() < 1e-9) return -1;  // seen end-on: no sides to look at
  const Eigen::Vector2d n_img = Eigen::Vector2d(-dir_img.y(), dir_img.x()).normalized();
  const double f_px = 0.5 * (K.fx + K.fy);
  const double step_m = line_sample_step_m(cfg.sample_step_m);
  const int steps = static_cast<int>(std::floor(length_m / step_m));
  int told = 0, out = 0;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector3d p_cam = line.p0_m + (i * step_m / length_m) * d_cam;
    const Eigen::Vector2d uv = project_px(K, p_cam);
    const float z = depth_around(depth_m, uv.x(), uv.y(), 0);
    if (!(z > 0) || z < p_cam.z() - cfg.on_line_m) continue;  // no reading, or hidden behind something nearer
    ++told;
    if (std::abs(z - p_cam.z()) > cfg.on_line_m) continue;  // seen through: nothing on the line here
    const double margin_m = cfg.margin_m + cfg.margin_per_m2 * p_cam.z() * p_cam.z();
    const int side_half_px = static_cast<int>(std::lround(cfg.side_window_m * f_px / p_cam.z()));
    bool stands_out = false;
    for (const double offset_m : {cfg.offset_near_m, cfg.offset_far_m})
      stands_out = stands_out || both_sides_off_surface(depth_m, uv, n_img, offset_m * f_px / p_cam.z(),
                                                        side_half_px, z, margin_m, cfg);
    out += stands_out;
  }
  return told ? static_cast<double>(out) / told : -1;
}

std::vector<Segment3D> keep_lines_standing_out(const std::vector<Segment3D>& lines, const cv::Mat& depth_m,
                                               const Intrinsics& K, const LineSupportConfig& cfg,
                                               std::vector<DroppedLine>* dropped) {
  if (!cfg.enabled) return lines;
  std::vector<Segment3D> kept;
  for (const Segment3D& l : lines) {
    const double share = line_stand_out_share(l, depth_m, K, cfg);
    if (share < 0 || share >= cfg.min_share) {
      kept.push_back(l);
    } else if (dropped) {
      DroppedLine d;
      d.line = l;
      d.check = DroppedLine::Check::StandsOut;
      d.share = share;
      dropped->push_back(d);
    }
  }
  return kept;
}

}  // namespace pushview
