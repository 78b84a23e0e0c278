// Ground truth from the ID passes (see ground_truth.hpp).
#include "sim/ground_truth.hpp"

#include <opencv2/core.hpp>

#include "sim/mesh_builder.hpp"

namespace pushview::sim {

GroundTruth ground_truth(const SceneModel& m, const IdRender& all, SceneRenderer& r) {
  GroundTruth gt;
  const int ti = m.target_index();
  for (size_t i = 0; i < m.fruits.size(); ++i) {
    const IdRender solo = r.ids(m, int(i));
    cv::Mat full = (solo.cat == kFruit);
    cv::Mat vis = (all.cat == kFruit) & (all.idx == m.fruits[i].id);
    vis &= full;  // same triangles, same raster: a no-op kept as a guarantee
    const int nf = cv::countNonZero(full), nv = cv::countNonZero(vis);
    gt.full.push_back(full);
    gt.visible.push_back(vis);
    gt.visible_fraction.push_back(nf > 0 ? double(nv) / nf : 0.0);
  }
  gt.branch_visible_px.assign(m.branches.size(), 0);
  std::vector<int> inside(m.branches.size(), 0);
  const cv::Mat* tfull = ti >= 0 ? &gt.full[ti] : nullptr;
  for (int y = 0; y < all.cat.rows; ++y) {
    const uint8_t* c = all.cat.ptr<uint8_t>(y);
    const uint16_t* id = all.idx.ptr<uint16_t>(y);
    const uint8_t* tf = tfull ? tfull->ptr<uint8_t>(y) : nullptr;
    for (int x = 0; x < all.cat.cols; ++x) {
      if (c[x] != kBranch || id[x] < 1 || id[x] > m.branches.size()) continue;
      ++gt.branch_visible_px[id[x] - 1];
      if (tf && tf[x]) ++inside[id[x] - 1];
    }
  }
  for (int v : inside) gt.occludes_target.push_back(v >= kOccludesMinPx);
  return gt;
}

double target_visible_fraction(const SceneModel& m, SceneRenderer& r) {
  const int ti = m.target_index();
  if (ti < 0) return 0.0;
  const IdRender all = r.ids(m);
  const IdRender solo = r.ids(m, ti);
  const cv::Mat full = (solo.cat == kFruit);
  const cv::Mat vis = (all.cat == kFruit) & (all.idx == m.fruits[ti].id) & full;
  const int nf = cv::countNonZero(full);
  return nf > 0 ? double(cv::countNonZero(vis)) / nf : 0.0;
}

}  // namespace pushview::sim
