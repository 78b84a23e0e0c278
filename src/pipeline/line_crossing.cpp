// Lines across a branch (see line_crossing.hpp; docs/method.md).
#include "pipeline/line_crossing.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/geometry.hpp"
#include "pipeline/line_support.hpp"

namespace pushview {
namespace {

// The angle between the two lines' directions, in radians, in [0, pi/2].
double angle_between_rad(const Segment3D& a, const Segment3D& b) {
  return deg_to_rad(undirected_angle_deg(a.p1_m - a.p0_m, b.p1_m - b.p0_m));
}

}  // namespace

double share_within_band(const Segment3D& line, const Segment3D& other, const LineCrossingConfig& cfg) {
  const int n = std::max(1, static_cast<int>(std::floor(length_m(line) / line_sample_step_m(cfg.sample_step_m))));
  int within = 0;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector3d p = line.p0_m + (double(k) / n) * (line.p1_m - line.p0_m);
    within += point_segment_distance<3>(p, other.p0_m, other.p1_m) <= cfg.band_m;
  }
  return double(within) / (n + 1);
}

std::vector<Segment3D> drop_lines_across_branches(const std::vector<Segment3D>& lines, const LineCrossingConfig& cfg,
                                                  std::vector<DroppedLine>* dropped) {
  if (!cfg.enabled) return lines;
  std::vector<size_t> order(lines.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return length_m(lines[a]) > length_m(lines[b]); });
  std::vector<char> keep(lines.size(), 1);
  std::vector<size_t> kept;
  for (size_t i : order) {
    for (size_t k : kept) {
      const double angle_rad = angle_between_rad(lines[i], lines[k]);
      if (angle_rad <= cfg.min_angle_rad) continue;  // along it: a merge, not a crossing
      const double share = share_within_band(lines[i], lines[k], cfg);
      if (share >= cfg.min_share) {
        keep[i] = 0;
        if (dropped) {
          DroppedLine d;
          d.line = lines[i];
          d.check = DroppedLine::Check::Crossing;
          d.share = share;
          d.crossed = lines[k];
          d.angle_deg = rad_to_deg(angle_rad);
          dropped->push_back(d);
        }
        break;
      }
    }
    if (keep[i]) kept.push_back(i);
  }
  std::vector<Segment3D> out;
  for (size_t i = 0; i < lines.size(); ++i)
    if (keep[i]) out.push_back(lines[i]);
  return out;
}

}  // namespace pushview
