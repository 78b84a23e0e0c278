// Sec. V-B and Algorithm 1 for the chosen fruit (see branch_lines.hpp).
#include "pipeline/branch_lines.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_depth.hpp"
#include "pipeline/branch_segmentation.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/hough3d.hpp"
#include "pipeline/line_crossing.hpp"
#include "pipeline/line_support.hpp"
#include "pipeline/working_resolution.hpp"

namespace pushview {
namespace {

// Colour (Sec. V-B, after colour constancy) fused with depth geometry
// (branch_depth.hpp), or the printed colour-only rule on the HSV frame.
bool fused_branch_rule(const PipelineConfig& cfg) { return cfg.colour_constancy.enabled || cfg.branch_depth.enabled; }

void detect_lines_at(PipelineResult& r, const cv::Mat& hsv, const Frame& f, const cv::Mat& fruit_mask, double max_depth,
                     const PipelineConfig& cfg, StageClock& clock) {
  // The branch geometry and the 3D lines read the depth through
  // depth_for_branches (a 5x5 median against speckle); the frame stays as read.
  const cv::Mat depth_m = cfg.branch_depth.enabled ? depth_for_branches(f.depth_m, cfg.branch_depth) : f.depth_m;
  const cv::Mat branch =
      fused_branch_rule(cfg)
          ? segment_branches_fused(f.bgr, f.depth_m, depth_m, fruit_mask, f.K, max_depth, cfg.colour_constancy,
                                   cfg.branch, cfg.branch_depth)
          : segment_branches(hsv, f.depth_m, fruit_mask, max_depth, cfg.branch);
  clock.lap("branch_segmentation");
  const std::vector<BranchSegment2D> segs2d = detect_segments_2d(branch, cfg.hough2d);
  for (const auto& s : segs2d) r.lines_2d.push_back(s.seg);
  clock.lap("hough2d");
  r.lines = cfg.line_estimator ? cfg.line_estimator->detect(segs2d, branch, depth_m, f.K)
                               : detect_segments_3d(segs2d, branch, depth_m, f.K, cfg.hough3d);
  // Lines found on a surface, not standing in front of it, are no branch.
  r.dropped_lines.clear();
  r.lines = keep_lines_standing_out(r.lines, depth_m, f.K, cfg.line_support, &r.dropped_lines);
  // A line across a longer one is that branch's width or a stalk on it.
  r.lines = drop_lines_across_branches(r.lines, cfg.line_crossing, &r.dropped_lines);
  clock.lap(cfg.line_estimator && cfg.line_estimator->name() != "hough3d" ? "lines_3d" : "hough3d");
}

}  // namespace

// Sec. V-B and Algorithm 1 on the frame at its working resolution
// (branch.work_focal_px; working_resolution.hpp); the 2D segments are
// reported in the frame's own pixels, the 3D lines are metric either way.
void detect_lines(PipelineResult& r, const cv::Mat& hsv, const Frame& f, const cv::Mat& fruit_mask, double max_depth,
                  const PipelineConfig& cfg, StageClock& clock) {
  // Never narrower than the width the 2D Hough's pixel lengths are set for:
  // below it the pixel grid, not the focal length, limits what it finds.
  const double scale = std::max(working_scale(f.K, cfg.branch.work_focal_px),
                                cfg.hough2d.reference_width_px / std::max(1, f.bgr.cols));
  if (scale >= 1.0) return detect_lines_at(r, hsv, f, fruit_mask, max_depth, cfg, clock);
  const Frame fw = frame_at_scale(f, scale);
  // Only the printed colour-only rule reads this HSV frame; the fused rule
  // converts the frame after its colour normalisation.
  cv::Mat hsv_w;
  if (!fused_branch_rule(cfg)) cv::cvtColor(fw.bgr, hsv_w, cv::COLOR_BGR2HSV);
  const size_t first = r.lines_2d.size();
  detect_lines_at(r, hsv_w, fw, mask_at_size(fruit_mask, fw.bgr.size()), max_depth, cfg, clock);
  for (size_t i = first; i < r.lines_2d.size(); ++i) r.lines_2d[i] = segment_between(r.lines_2d[i], fw.K, f.K);
}

// No fruit is a branch: the target's pixels and every fruit-shaped candidate's.
cv::Mat branch_exclusion(const FruitBlob& target, const std::vector<FruitBlob>& candidates, const Frame& f,
                         const PipelineConfig& cfg) {
  return fruit_pixels_for_branches(target, candidates, f.K, cfg.fruit, cfg.branch.fruit_min_inscribed_diameters);
}

}  // namespace pushview
