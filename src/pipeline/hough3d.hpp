// Algorithm 1 (Sec. V-B), the 3D extension of the Hough transform. For each
// 2D segment: the plane Pi through the camera centre and the segment, with
// normal N = r1 x r2 (r_i the back-projected rays of the end points; the
// printed (u1,v1) x (u2,v2) is a slip, docs/method.md); the branch points
// with |N . p| < d_Pi (the printed "filtered out" is a slip: these are
// kept) whose image lies along the segment; the rotation R(K, alpha) that
// takes N onto z (K = z x N normalised, cos alpha = z.N / |z||N|), so the kept
// points lie near z' = 0; their (x', y') rasterised on a metric grid (the
// "new 2D image"); a second Hough there; each found segment lifted back with
// R(K, -alpha). Two branches that overlap in the image at different depths
// are two lines in the plane's raster, hence two 3D segments.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera.hpp"
#include "pipeline/config.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/line_estimator.hpp"
#include "pipeline/result.hpp"

namespace pushview {

struct BranchPoints {
  std::vector<Eigen::Vector2f> uv;  // pixel
  std::vector<Eigen::Vector3d> p_cam;
};

// m applied to the branch pixels that have depth (every `stride`-th pixel).
BranchPoints branch_points(const cv::Mat& branch_mask, const cv::Mat& depth_m, const Intrinsics& K, int stride);

// The rotation that takes the unit plane normal n onto the z axis.
Eigen::Matrix3d rotation_normal_to_z(const Eigen::Vector3d& n);

// The 3D segments from one 2D segment (Algorithm 1, lines 5-11), at least
// cfg.min_length_m long. With `short_out`, the lines between
// cfg.short_min_length_m and cfg.min_length_m go there.
std::vector<Segment3D> extend_segment_to_3d(const BranchSegment2D& s, const BranchPoints& pts, const Intrinsics& K,
                                            const Hough3DConfig& cfg, std::vector<Segment3D>* short_out = nullptr);

// The short lines that continue one of `lines` across a gap (the
// cfg.short_* rule): parallel to it, on its line, and their nearer end
// within cfg.short_max_gap_m of its extent.
std::vector<Segment3D> collinear_continuations(const std::vector<Segment3D>& short_lines,
                                               const std::vector<Segment3D>& lines, const Hough3DConfig& cfg);

// Merges 3D segments that are near-parallel and near each other (the same
// branch found from several 2D segments).
std::vector<Segment3D> merge_similar_3d(std::vector<Segment3D> segs, const Hough3DConfig& cfg);

// The whole of Algorithm 1 after the 2D Hough: every 2D segment extended,
// duplicates merged.
std::vector<Segment3D> detect_segments_3d(const std::vector<BranchSegment2D>& segs2d, const cv::Mat& branch_mask,
                                          const cv::Mat& depth_m, const Intrinsics& K, const Hough3DConfig& cfg);

// Algorithm 1 behind the line-estimator interface ("lines": "hough3d").
class Hough3DLines : public LineEstimator {
 public:
  explicit Hough3DLines(const Hough3DConfig& cfg) : cfg_(cfg) {}
  std::string name() const override { return "hough3d"; }
  std::vector<Segment3D> detect(const std::vector<BranchSegment2D>& segs2d, const cv::Mat& branch_mask,
                                const cv::Mat& depth_m, const Intrinsics& K) const override {
    return detect_segments_3d(segs2d, branch_mask, depth_m, K, cfg_);
  }

 private:
  Hough3DConfig cfg_;
};

}  // namespace pushview
