// The RANSAC line baseline beside Algorithm 1 (Sec. V-B; docs/method.md,
// "Line estimators"): the branch pixels with depth back-projected into a
// pcl::PointCloud, a voxel-grid filter, then one line after the other by
// pcl::SACSegmentation with SACMODEL_LINE (its inliers removed before the
// next), each inlier set cut into segments where consecutive inliers along
// the line are further apart than max_gap_m. At most max_points voxels
// enter RANSAC (a seeded random subsample; the counts and the gap then
// scale with the kept share), so a large mask's time stays bounded. The 2D segments are not used:
// this is the estimator a user would reach for on the point cloud alone.
#pragma once

#include "pipeline/config.hpp"
#include "pipeline/line_estimator.hpp"

namespace pushview {

class RansacLines : public LineEstimator {
 public:
  explicit RansacLines(const RansacLinesConfig& cfg) : cfg_(cfg) {}
  std::string name() const override { return "ransac"; }
  std::vector<Segment3D> detect(const std::vector<BranchSegment2D>& segs2d, const cv::Mat& branch_mask,
                                const cv::Mat& depth_m, const Intrinsics& K) const override;

 private:
  RansacLinesConfig cfg_;
};

// The pieces of the inliers' positions t along a line (sorted or not) cut
// where two consecutive ones are more than max_gap apart: [t_lo, t_hi] and
// the count of each, pieces with fewer than min_points dropped.
struct LinePiece {
  double t_lo = 0, t_hi = 0;
  int points = 0;
};
std::vector<LinePiece> cut_at_gaps(std::vector<double> t, double max_gap, int min_points);

}  // namespace pushview
