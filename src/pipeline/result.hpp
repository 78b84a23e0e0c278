// Plain result structs of one pipeline run. They mirror the run-result
// format `pushview-result/1` of docs/format.md (src/eval writes them).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "config.hpp"

namespace pushview {

enum class Status { Ok, NoFruit, NotOccluded, NoBranch };
const char* to_string(Status s);

// Who chose the target: the pipeline's own rule, or the caller (target_px).
enum class TargetSource { Auto, Request };
const char* to_string(TargetSource s);

// Why an occluded fruit got no push (status no_branch; docs/format.md):
// no 3D line at all, lines but none in front of the fruit near its view
// (Algorithm 2), a hidden part that reads no depth where the visible part
// does (the occluder is nearer than the sensor's range or too dark to read,
// so no 3D line can be found on it), or neither part reading depth (the
// fruit itself is nearer than that range or outside the depth's view).
enum class NoBranchReason { None, NoLines, NoneInFront, OccluderWithoutDepth, FruitWithoutDepth };
const char* to_string(NoBranchReason r);

// The elliptical cone of Sec. VI-A: apex at the camera centre, axis towards
// the fruit centre p_c, semi-axes a_m, b_m at distance |p_c| along
// x_axis / y_axis (unit vectors orthogonal to the axis, in the camera frame).
struct ViewFrustum {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  // p_c
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();
  double a_m = 0.0, b_m = 0.0;
};

struct Segment2D {
  Eigen::Vector2d p0_px, p1_px;
};

struct Segment3D {
  Eigen::Vector3d p0_m, p1_m;
  bool near_view = false;  // within d_V of the frustum and in front of the fruit
};

inline double length_m(const Segment3D& s) { return (s.p1_m - s.p0_m).norm(); }

struct FruitEstimate {
  FruitType type = FruitType::Orange;
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  // completed centroid (u-hat_c, v-hat_c)
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();   // p-hat_c
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();     // (w-hat_f, h-hat_f) in metres
  Eigen::Vector2d size_px = Eigen::Vector2d::Zero();
  cv::Mat mask_visible;  // CV_8UC1 full image, 255 = M (segmented visible part)
  cv::Mat mask_full;     // CV_8UC1 full image, 255 = completed fruit
  cv::Rect roi;          // the ROI in the image (may extend past the border)
  double occlusion_ratio = 0.0;
  bool occluded = false;
  Eigen::Vector2d view_gradient = Eigen::Vector2d::Zero();  // unit O_f (image plane)
  double visible_depth_m = 0.0;  // median depth of the visible fruit
  ViewFrustum frustum;
};

struct PushAction {
  int line_index = -1;  // into PipelineResult::lines
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit, camera frame
  double distance_m = 0.0;
  Eigen::Vector3d tool_axis = Eigen::Vector3d::Zero();  // unit, camera frame: the approach axis
  bool crosses_frustum = false;  // which case of the push-point rule applied
};

// One candidate of the automatic target choice as it was scored
// (docs/method.md, "Target choice", steps 3-5), for `pushview run --explain`;
// not part of result.json. The factors that took part are flagged.
struct CandidateScore {
  FruitType type = FruitType::Orange;
  bool type_known = true;      // false: the green window's guess
  cv::Rect bbox;               // visible part's box, image pixels
  double area_px = 0;          // visible part
  double depth_m = 0;          // its median depth
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  // quick completion's centre
  double occlusion_ratio = 0;  // quick completion's area(hidden) / area(visible)
  bool occluded = false;       // occluded_weight applied
  bool at_border = false;      // border_weight applied
  bool holds_centre = false;   // centre_weight applied
  bool branch_crossed = false; // branch_weight applied (step 5)
  double score = 0;            // the final score; the highest is the target (target.occluded_first: the occluded first)
  bool chosen = false;
};

// A 3D line that one of the checks after the estimator dropped
// (docs/method.md, "Lines that stand out" and "Lines across a branch"), for
// `pushview run --explain`; not part of result.json.
struct DroppedLine {
  enum class Check { StandsOut, Crossing };
  Segment3D line{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), false};
  Check check = Check::StandsOut;
  double share = 0;     // StandsOut: share of its told samples that stand out; Crossing: share within the band
  Segment3D crossed{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), false};  // Crossing: the longer kept line it crosses
  double angle_deg = 0; // Crossing: between the two
};

struct PipelineResult {
  Status status = Status::NoFruit;
  TargetSource target_source = TargetSource::Auto;
  NoBranchReason no_branch_reason = NoBranchReason::None;  // set with status NoBranch only
  std::optional<FruitEstimate> fruit;
  std::vector<Segment2D> lines_2d;  // after similar-line removal
  std::vector<Segment3D> lines;     // every detected 3D segment
  std::optional<PushAction> push;
  std::vector<std::pair<std::string, double>> timings_ms;  // per stage, then "total"
  // The ranked candidates of the automatic choice, when there were several
  // (empty with a named pixel or a single candidate).
  std::vector<CandidateScore> candidates;
  // The 3D lines the checks after the estimator dropped, for the frame's
  // last line detection.
  std::vector<DroppedLine> dropped_lines;
};

}  // namespace pushview
