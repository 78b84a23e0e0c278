// Algorithm 2, the pushing-line decision (see line_decision.hpp).
#include "pipeline/line_decision.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "pipeline/view_frustum.hpp"

namespace pushview {

double perpendicularity_gap(const Segment3D& s, const Eigen::Vector2d& o_f, const Intrinsics& K) {
  const Eigen::Vector2d l = project_px(K, s.p1_m) - project_px(K, s.p0_m);
  if (l.norm() < 1e-9 || o_f.norm() < 1e-9) return M_PI / 2;
  const double c = std::min(1.0, std::abs(l.normalized().dot(o_f.normalized())));
  return std::abs(std::acos(c) - M_PI / 2);
}

int hidden_pixels_crossed(const std::vector<Segment3D>& lines, const FruitEstimate& fruit, const Intrinsics& K) {
  if (fruit.mask_full.empty() || fruit.mask_visible.size() != fruit.mask_full.size()) return 0;
  const cv::Rect image(0, 0, fruit.mask_full.cols, fruit.mask_full.rows);
  const double z_c = fruit.center_m.z();
  // One sample per pixel, at most a few image diagonals' worth (a line
  // nearly through the camera centre projects far beyond the image).
  const double cap = 4.0 * (fruit.mask_full.cols + fruit.mask_full.rows);
  int best = 0;
  for (const Segment3D& s : lines) {
    if (s.p0_m.z() <= 0 || s.p1_m.z() <= 0) continue;
    const double len_px = (project_px(K, s.p1_m) - project_px(K, s.p0_m)).norm();
    const int n = std::max(2, static_cast<int>(std::ceil(std::min(len_px, cap))) + 1);
    int hidden = 0, visible = 0;
    cv::Point last(-1, -1);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = s.p0_m + (s.p1_m - s.p0_m) * (double(i) / (n - 1));
      const Eigen::Vector2d q = project_px(K, p);
      const cv::Point px(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
      if (px == last) continue;  // samples even in 3D bunch in the image where the line recedes: count pixels
      last = px;
      if (!image.contains(px) || !fruit.mask_full.at<uchar>(px)) continue;
      if (fruit.mask_visible.at<uchar>(px))
        ++visible;
      else if (p.z() < z_c)
        ++hidden;
    }
    if (hidden > visible) best = std::max(best, hidden);
  }
  return best;
}

int decide_push_line(std::vector<Segment3D>& lines, const ViewFrustum& V, const Eigen::Vector2d& o_f,
                     const Intrinsics& K, const LineDecisionConfig& cfg) {
  int best = -1;
  double best_gap = 1e9;
  const double z_c = V.center_m.z();
  // In front of the fruit: nearer than its centre (Algorithm 2), or, with
  // front_radii, nearer than the centre by that many of the fruit's radii.
  const double r_fruit = std::min(V.a_m, V.b_m) / std::max(cfg.frustum_margin, 1e-9);
  const double z_front = z_c - cfg.front_radii * r_fruit;
  for (size_t i = 0; i < lines.size(); ++i) {
    Segment3D& s = lines[i];
    if (s.p0_m.z() <= 0 || s.p1_m.z() <= 0) {
      s.near_view = false;
      continue;
    }
    const SegmentFrustumRelation rel = relate_segment(V, s.p0_m, s.p1_m);
    s.near_view = rel.distance_m < cfg.d_v_m && rel.closest_m.z() < z_front;
    if (!s.near_view) continue;
    const double gap = perpendicularity_gap(s, o_f, K) / (M_PI / 2) +
                       cfg.distance_weight * rel.distance_m / std::max(cfg.d_v_m, 1e-9);
    if (gap < best_gap) best_gap = gap, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace pushview
