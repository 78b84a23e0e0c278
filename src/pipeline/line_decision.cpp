// Algorithm 2, the pushing-line decision (see line_decision.hpp).
#include "pipeline/line_decision.hpp"

#include <cmath>

#include "pipeline/view_frustum.hpp"

namespace pushview {

double perpendicularity_gap(const Segment3D& s, const Eigen::Vector2d& o_f, const Intrinsics& K) {
  const Eigen::Vector2d l = project_px(K, s.p1_m) - project_px(K, s.p0_m);
  if (l.norm() < 1e-9 || o_f.norm() < 1e-9) return M_PI / 2;
  const double c = std::min(1.0, std::abs(l.normalized().dot(o_f.normalized())));
  return std::abs(std::acos(c) - M_PI / 2);
}

int decide_push_line(std::vector<Segment3D>& lines, const ViewFrustum& V, const Eigen::Vector2d& o_f,
                     const Intrinsics& K, const LineDecisionConfig& cfg) {
  int best = -1;
  double best_gap = 1e9;
  const double z_c = V.center_m.z();
  for (size_t i = 0; i < lines.size(); ++i) {
    Segment3D& s = lines[i];
    if (s.p0_m.z() <= 0 || s.p1_m.z() <= 0) {
      s.near_view = false;
      continue;
    }
    const SegmentFrustumRelation rel = relate_segment(V, s.p0_m, s.p1_m);
    s.near_view = rel.distance_m < cfg.d_v_m && rel.closest_m.z() < z_c;
    if (!s.near_view) continue;
    const double gap = perpendicularity_gap(s, o_f, K) / (M_PI / 2) +
                       cfg.distance_weight * rel.distance_m / std::max(cfg.d_v_m, 1e-9);
    if (gap < best_gap) best_gap = gap, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace pushview
