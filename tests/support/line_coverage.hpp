// The coverage rule of the line metrics (docs/format.md, "Line recall") for
// the pipeline tests, which link no metrics layer: the share of a branch's
// 1 cm samples that some line within 15 degrees passes within 3 cm of.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/geometry.hpp"
#include "pipeline/result.hpp"
#include "support/raycast.hpp"

namespace pushview::test {

inline double branch_coverage(const std::vector<Segment3D>& lines, const Cylinder& c) {
  const double len = (c.b - c.a).norm();
  const int n = static_cast<int>(std::floor(len / 0.01)) + 1;
  int covered = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = c.a + (c.b - c.a) * std::min(1.0, i * 0.01 / len);
    for (const auto& l : lines)
      if (line_angle(l.p1_m - l.p0_m, c.b - c.a) < 15 * M_PI / 180 &&
          point_segment_distance<3>(p, l.p0_m, l.p1_m) < 0.03) {
        ++covered;
        break;
      }
  }
  return double(covered) / n;
}

}  // namespace pushview::test
