// RANSAC lines on PCL (see ransac_lines.hpp).
#include "pcl_lines/ransac_lines.hpp"

#include <algorithm>
#include <cmath>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/random_sample.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "pipeline/hough3d.hpp"

namespace pushview {

std::vector<LinePiece> cut_at_gaps(std::vector<double> t, double max_gap, int min_points) {
  std::vector<LinePiece> pieces;
  if (t.empty()) return pieces;
  std::sort(t.begin(), t.end());
  LinePiece cur{t.front(), t.front(), 1};
  auto flush = [&] {
    if (cur.points >= min_points) pieces.push_back(cur);
  };
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i] - cur.t_hi > max_gap) {
      flush();
      cur = LinePiece{t[i], t[i], 0};
    }
    cur.t_hi = t[i];
    ++cur.points;
  }
  flush();
  return pieces;
}

std::vector<Segment3D> RansacLines::detect(const std::vector<BranchSegment2D>&, const cv::Mat& branch_mask,
                                           const cv::Mat& depth_m, const Intrinsics& K) const {
  std::vector<Segment3D> out;
  if (branch_mask.empty()) return out;
  const BranchPoints pts = branch_points(branch_mask, depth_m, K, cfg_.point_stride);
  if (pts.p_cam.size() < static_cast<size_t>(std::max(2, cfg_.min_inliers))) return out;

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_cam(new pcl::PointCloud<pcl::PointXYZ>);
  cloud_cam->reserve(pts.p_cam.size());
  for (const auto& p_cam : pts.p_cam) cloud_cam->emplace_back(float(p_cam.x()), float(p_cam.y()), float(p_cam.z()));

  pcl::PointCloud<pcl::PointXYZ>::Ptr remaining_cam(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> voxels;
  voxels.setInputCloud(cloud_cam);
  const float leaf_m = static_cast<float>(cfg_.voxel_m);
  voxels.setLeafSize(leaf_m, leaf_m, leaf_m);
  voxels.filter(*remaining_cam);
  // Point cap: a large mask (a stress frame) keeps at most max_points
  // voxels, a uniform random subsample with a fixed seed, so that the
  // RANSAC time stays bounded and runs repeat.
  double kept_share = 1.0;
  if (cfg_.max_points > 0 && remaining_cam->size() > static_cast<size_t>(cfg_.max_points)) {
    kept_share = double(cfg_.max_points) / double(remaining_cam->size());
    pcl::PointCloud<pcl::PointXYZ>::Ptr capped_cam(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::RandomSample<pcl::PointXYZ> sample;
    sample.setInputCloud(remaining_cam);
    sample.setSample(static_cast<unsigned int>(cfg_.max_points));
    sample.setSeed(1);
    sample.filter(*capped_cam);
    remaining_cam = capped_cam;
  }
  // Counts and gaps at the subsample's density.
  const int min_inliers = std::max(2, static_cast<int>(std::ceil(cfg_.min_inliers * kept_share)));
  const int min_segment_points = std::max(2, static_cast<int>(std::ceil(cfg_.min_segment_points * kept_share)));
  const double max_gap_m = cfg_.max_gap_m / kept_share;

  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_LINE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setMaxIterations(cfg_.max_iterations);
  sac.setDistanceThreshold(cfg_.inlier_dist_m);

  pcl::ExtractIndices<pcl::PointXYZ> extract;
  for (int line = 0; line < cfg_.max_lines; ++line) {
    if (remaining_cam->size() < static_cast<size_t>(min_inliers)) break;
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coeffs;
    sac.setInputCloud(remaining_cam);
    sac.segment(*inliers, coeffs);
    if (inliers->indices.size() < static_cast<size_t>(min_inliers) || coeffs.values.size() < 6) break;
    // SACMODEL_LINE: a point on the line and its direction.
    const Eigen::Vector3d o_cam(coeffs.values[0], coeffs.values[1], coeffs.values[2]);
    Eigen::Vector3d dir_cam(coeffs.values[3], coeffs.values[4], coeffs.values[5]);
    if (dir_cam.norm() > 0) {
      dir_cam.normalize();
      std::vector<double> t_m;
      t_m.reserve(inliers->indices.size());
      for (int i : inliers->indices) {
        const pcl::PointXYZ& q = (*remaining_cam)[static_cast<size_t>(i)];
        t_m.push_back((Eigen::Vector3d(q.x, q.y, q.z) - o_cam).dot(dir_cam));
      }
      for (const LinePiece& piece : cut_at_gaps(std::move(t_m), max_gap_m, min_segment_points)) {
        if (piece.t_hi - piece.t_lo < cfg_.min_length_m) continue;
        Segment3D seg{o_cam + piece.t_lo * dir_cam, o_cam + piece.t_hi * dir_cam, false};
        if (seg.p0_m.z() > 0 && seg.p1_m.z() > 0) out.push_back(seg);
      }
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr rest_cam(new pcl::PointCloud<pcl::PointXYZ>);
    extract.setInputCloud(remaining_cam);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*rest_cam);
    remaining_cam = rest_cam;
  }
  return out;
}

}  // namespace pushview
