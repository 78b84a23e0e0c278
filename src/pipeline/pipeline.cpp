// The method of the paper as a short script of stage calls (see pipeline.hpp).
#include "pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <list>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "pipeline/angular_size.hpp"
#include "pipeline/branch_depth.hpp"
#include "pipeline/branch_segmentation.hpp"
#include "pipeline/colour_constancy.hpp"
#include "pipeline/components.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_appendages.hpp"
#include "pipeline/fruit_at_pixel.hpp"
#include "pipeline/fruit_segmentation.hpp"
#include "pipeline/fruit_surface_grow.hpp"
#include "pipeline/hough2d.hpp"
#include "pipeline/hough3d.hpp"
#include "pipeline/line_decision.hpp"
#include "pipeline/line_support.hpp"
#include "pipeline/no_branch_reason.hpp"
#include "pipeline/push_action.hpp"
#include "pipeline/roi.hpp"
#include "pipeline/sphere_completion.hpp"
#include "pipeline/view_frustum.hpp"
#include "pipeline/view_gradient.hpp"
#include "pipeline/working_resolution.hpp"

namespace pushview {
namespace {

constexpr int kMaxRequestCandidates = 64;  // fruits searched for a requested target pixel

class StageClock {
 public:
  explicit StageClock(PipelineResult& r) : r_(r), start_(now()), last_(start_) {}
  // A stage timed twice (the completion, or the target choice, around the
  // lines found during the choice) adds to its first entry.
  void lap(const char* stage) {
    const auto t = now();
    auto it = std::find_if(r_.timings_ms.begin(), r_.timings_ms.end(), [&](const auto& e) { return e.first == stage; });
    if (it == r_.timings_ms.end()) r_.timings_ms.emplace_back(stage, ms(last_, t));
    else it->second += ms(last_, t);
    last_ = t;
  }
  void finish() { r_.timings_ms.emplace_back("total", ms(start_, now())); }

 private:
  using Clock = std::chrono::steady_clock;
  static Clock::time_point now() { return Clock::now(); }
  static double ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  }
  PipelineResult& r_;
  Clock::time_point start_, last_;
};

// Pixels of the ROI that stand in front of the fruit's silhouette: non-fruit
// pixels nearer than the visible fruit's median depth plus half a radius
// (OccluderMaskConfig).
// Depth holes (D435 edges) take the nearest non-fruit reading around them,
// and ROI pixels outside the image count as occluders (truncated fruit).
cv::Mat occluder_mask(const cv::Mat& depth_roi, const cv::Mat& visible_roi, const cv::Rect& roi, const cv::Size& image,
                      double z_fruit, double radius_m, double diameter_px, const OccluderMaskConfig& cfg) {
  cv::Mat z = depth_roi.clone();
  z.setTo(1e6f, (depth_roi <= 0) | (visible_roi > 0));
  const int hole_window =
      std::max(3, 2 * static_cast<int>(std::lround(0.5 * (cfg.hole_fill_diameters * diameter_px - 1))) + 1);
  cv::Mat filled;
  cv::erode(z, filled, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(hole_window, hole_window)));
  z = depth_roi.clone();
  filled.copyTo(z, depth_roi <= 0);
  cv::Mat occ = (z < static_cast<float>(z_fruit + cfg.depth_margin_radii * radius_m)) & (visible_roi == 0);
  cv::Mat inside = cv::Mat::zeros(roi.size(), CV_8UC1);
  const cv::Rect in_img = (roi & cv::Rect(0, 0, image.width, image.height)) - roi.tl();
  inside(in_img).setTo(255);
  occ.setTo(255, inside == 0);
  return occ;
}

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
  r.lines = keep_lines_standing_out(r.lines, depth_m, f.K, cfg.line_support);
  clock.lap(cfg.line_estimator && cfg.line_estimator->name() != "hough3d" ? "lines_3d" : "hough3d");
}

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

// Fruit centre depth (docs/method.md): the depth at the completed centroid
// is often on the occluder, so take the visible median depth plus the
// radius, along the ray, of a completed mask whose box (in the image) is box.
double centre_depth_m(const cv::Rect& box, const Intrinsics& K, double z_vis) {
  const Eigen::Vector2d t = angular_extent(box, K);
  return z_vis + 0.25 * (t.x() + t.y()) * z_vis;
}

// Width and height in metres of that completed mask at the centre's
// distance along the ray through centre_px.
Eigen::Vector2d completed_size_m(const cv::Rect& box, const Eigen::Vector2d& centre_px, const Intrinsics& K,
                                 double z_vis) {
  const double distance = centre_depth_m(box, K, z_vis) * pixel_ray(K, centre_px.x(), centre_px.y()).norm();
  return angular_extent(box, K) * distance;
}

// The box of a mask of the ROI roi, in image pixels.
cv::Rect image_box(const cv::Mat& roi_mask, const cv::Rect& roi) { return cv::boundingRect(roi_mask) + roi.tl(); }

Eigen::Vector2d mask_size_px(const cv::Mat& mask) {
  const cv::Rect bb = cv::boundingRect(mask);
  return {double(bb.width), double(bb.height)};
}

// How far a diameter lies outside the profile's plausible range, as a share
// of the bound it passes, less the tolerance; <= 0 inside.
double range_excess(double d_m, const FruitProfile& p, double tolerance) {
  if (d_m > p.max_diameter_m) return d_m / p.max_diameter_m - 1 - tolerance;
  if (d_m < p.min_diameter_m) return 1 - d_m / p.min_diameter_m - tolerance;
  return -tolerance;
}

// Sec. IV-B with the size guard (CompletionGuardConfig, docs/method.md
// "Completion size guard"): the estimator's completed ROI mask, or the
// ellipse's when the estimator's diameter is implausible and the
// ellipse's is nearer the plausible range.
cv::Mat checked_completion(const CompletionInput& cin, const cv::Rect& roi, const CompletionEstimator& completion,
                           const FruitProfile& profile, const Intrinsics& K, const PipelineConfig& cfg) {
  auto complete = [&](const CompletionEstimator& e) {
    const CompletionOutput out = e.complete(cin);
    return out.full_mask.empty() ? cin.visible_mask.clone() : out.full_mask;
  };
  cv::Mat full = complete(completion);
  const CompletionGuardConfig& g = cfg.completion_guard;
  if (!g.enabled || completion.name() == "ellipse") return full;
  auto excess = [&](const cv::Mat& m) {
    const cv::Rect box = image_box(m, roi);
    return range_excess(completed_size_m(box, box_centre_px(box), K, cin.fruit_depth_m).maxCoeff(), profile,
                        g.size_tolerance);
  };
  const double own = excess(full);
  if (own <= 0) return full;
  cv::Mat geometric = complete(EllipseCompletion(cfg.ellipse));
  return excess(geometric) < own ? geometric : full;
}

// Free space (FreeSpaceConfig): where the camera sees past the fruit's
// depth, the fruit is not; the completion leaves those pixels.
void remove_seen_behind(cv::Mat& full_roi, const CompletionInput& cin, double radius_m, const FreeSpaceConfig& cfg) {
  const double z = cin.fruit_depth_m;
  const float z_behind = static_cast<float>(z + cfg.margin_radii * radius_m + cfg.noise_per_m2 * z * z);
  full_roi.setTo(0, (cin.depth_m > z_behind) & (cin.visible_mask == 0));
}

// Sec. IV-B to VI-A for one segmented fruit: ROI, completion, occlusion
// ratio and view gradient, centre and size in 3D, view frustum.
FruitEstimate analyse_fruit(const FruitBlob& blob, const Frame& f, const PipelineConfig& cfg,
                            const CompletionEstimator& completion) {
  const double z_vis = blob.depth_median_m;
  const FruitProfile& profile = profile_for(cfg.fruit, blob.type);
  const double prior_px = profile.diameter_m * f.K.fx / z_vis;

  // Eq. (crop): the ROI D'_M, and what stands in front of the fruit in it.
  const cv::Rect roi = choose_roi(blob.bbox, prior_px, cfg.roi);
  CompletionInput cin;
  cin.visible_mask = crop_roi(blob.mask, roi);
  cin.depth_m = crop_roi(f.depth_m, roi);
  cin.fruit_depth_m = z_vis;
  cin.expected_diameter_px = prior_px;
  cin.occluder_mask = occluder_mask(cin.depth_m, cin.visible_mask, roi, f.bgr.size(), z_vis, 0.5 * profile.diameter_m,
                                    prior_px, cfg.occluder);

  // Sec. IV-B: the completed fruit M-hat', reinserted by r.
  cv::Mat full_roi = checked_completion(cin, roi, completion, profile, f.K, cfg);
  if (cfg.sphere_completion.enabled)
    widen_to_sphere(full_roi, roi, blob, f.depth_m, f.K, profile, cfg.sphere_completion);
  if (cfg.free_space.enabled) remove_seen_behind(full_roi, cin, 0.5 * profile.diameter_m, cfg.free_space);

  // Sec. V-A: occlusion ratio and view gradient.
  const ViewGradient g = view_gradient(cin.visible_mask, full_roi, cfg.view_gradient);
  FruitEstimate fruit;
  fruit.type = blob.type;
  fruit.mask_visible = blob.mask;
  fruit.mask_full = cv::Mat::zeros(f.bgr.size(), CV_8UC1);
  reinsert_roi(full_roi, roi, fruit.mask_full);
  fruit.roi = roi;
  fruit.occlusion_ratio = g.occlusion_ratio;
  fruit.occluded = g.occluded;
  fruit.view_gradient = g.o_f;
  fruit.visible_depth_m = z_vis;
  fruit.center_px = g.completed_centroid_px + Eigen::Vector2d(roi.x, roi.y);
  fruit.size_px = mask_size_px(full_roi);
  const cv::Rect box = image_box(full_roi, roi);
  fruit.center_m = backproject(f.K, fruit.center_px.x(), fruit.center_px.y(), centre_depth_m(box, f.K, z_vis));
  fruit.size_m = completed_size_m(box, fruit.center_px, f.K, z_vis);
  // Sec. VI-A: the view frustum.
  fruit.frustum = make_view_frustum(fruit.center_m, fruit.size_m, cfg.line_decision.frustum_margin);
  return fruit;
}

// Target rule (docs/method.md, "Target choice"), steps 3 and 4: the camera
// is pointed at the fruit of interest and the method is for occluded fruit,
// so the score of a candidate is its completed area, weighted by the
// centrality of its completed centre, by occluded_weight when the geometric
// completion finds it occluded (r_o), and by border_weight when its
// completion reaches the image border (a fruit cut by the frame is not the
// one aimed at), and by centre_weight when its visible part holds the
// image centre pixel (the camera, or a crop, is aimed at it) and colour
// found it: the first colour_found candidates (the depth sphere at the
// centre holds it by construction, and on a noisy far surface may be none).
// target.occluded_first restores the strict rule: occluded candidates first.
struct RankedCandidate {
  const FruitBlob* blob = nullptr;
  FruitEstimate quick;  // the geometric (ellipse) analysis
  double score = 0;
};

// The expected diameter in pixels of candidate c's fruit at its visible
// median depth (its profile's typical diameter).
double expected_diameter_px(const FruitBlob& c, const PipelineConfig& cfg, const Intrinsics& K) {
  return profile_for(cfg.fruit, c.type).diameter_m * K.fx / c.depth_median_m;
}

// Whether most of c's visible part (over half) lies within a candidate with
// a larger visible part: a part of that fruit, found again by another
// search (the central window, the depth sphere).
bool part_of_larger(const FruitBlob& c, const std::vector<FruitBlob>& candidates) {
  for (const FruitBlob& o : candidates) {
    if (&o == &c || o.area_px <= c.area_px) continue;
    const cv::Rect both = c.bbox & o.bbox;
    if (both.area() > 0 && cv::countNonZero(c.mask(both) & o.mask(both)) > 0.5 * c.area_px) return true;
  }
  return false;
}

std::vector<RankedCandidate> rank_candidates(const std::vector<FruitBlob>& candidates, const Frame& f,
                                             const PipelineConfig& cfg, size_t colour_found) {
  const TargetChoiceConfig& tc = cfg.target;
  const EllipseCompletion quick(cfg.ellipse);
  const Eigen::Vector2d centre(0.5 * (f.bgr.cols - 1), 0.5 * (f.bgr.rows - 1));
  const double sigma = tc.centrality_sigma_diagonal * 2.0 * centre.norm();
  const cv::Point centre_px(static_cast<int>(std::lround(centre.x())), static_cast<int>(std::lround(centre.y())));
  std::vector<RankedCandidate> out;
  for (const auto& c : candidates) {
    RankedCandidate rc{&c, analyse_fruit(c, f, cfg, quick), 0};
    const FruitEstimate& e = rc.quick;
    const double completed = cv::countNonZero(e.mask_full);
    if (tc.occluded_first) {
      rc.score = c.score * completed / std::max(1.0, c.area_px);
    } else {
      // The quick ellipse completes a fruit segmented only in part to that
      // part: its size in the score is at least the expected fruit's disc
      // at its depth (target.min_expected_area), unless it is a part of a
      // larger candidate (the same fruit found twice).
      const double d_px = c.depth_median_m > 0 ? expected_diameter_px(c, cfg, f.K) : 0.0;
      const double floor = part_of_larger(c, candidates) ? 0.0 : tc.min_expected_area * 0.25 * CV_PI * d_px * d_px;
      const double full = std::max(completed, floor);
      const double r = (e.center_px - centre).norm();
      rc.score = full * std::exp(-0.5 * r * r / (sigma * sigma));
      if (e.occluded) rc.score *= tc.occluded_weight;
      const cv::Rect bb = cv::boundingRect(e.mask_full);
      const bool at_border = bb.x <= 0 || bb.y <= 0 || bb.x + bb.width >= f.bgr.cols || bb.y + bb.height >= f.bgr.rows;
      if (at_border) rc.score *= tc.border_weight;
      if (out.size() < colour_found && c.mask.at<uchar>(centre_px)) rc.score *= tc.centre_weight;
    }
    out.push_back(std::move(rc));
  }
  return out;
}

const RankedCandidate* best_ranked(const std::vector<RankedCandidate>& ranked, bool occluded_first) {
  const RankedCandidate* best = nullptr;
  for (const auto& c : ranked) {
    const bool better = !best || (occluded_first ? (c.quick.occluded && !best->quick.occluded) ||
                                                       (c.quick.occluded == best->quick.occluded && c.score > best->score)
                                                 : c.score > best->score);
    if (better) best = &c;
  }
  return best;
}

// Step 5: the method is for fruit a branch hides, so an occluded candidate
// whose hidden part one of the frame's lines crosses in front of it
// (hidden_pixels_crossed) over branch_min_cross_diameters of its completed
// size has its score weighted by branch_weight.
void weight_by_branches(std::vector<RankedCandidate>& ranked, const std::vector<Segment3D>& lines,
                        const Intrinsics& K, const TargetChoiceConfig& tc) {
  for (auto& c : ranked)
    if (c.quick.occluded &&
        hidden_pixels_crossed(lines, c.quick, K) >= tc.branch_min_cross_diameters * c.quick.size_px.maxCoeff())
      c.score *= tc.branch_weight;
}

// Whether candidate c is a strip for a named pixel: its rotated box's long
// side at least fruit.request_strip_elongation times its largest inscribed
// disc's diameter (0: never).
bool strip_at_request(const FruitBlob& c, const FruitSegmentationConfig& fruit) {
  if (!(fruit.request_strip_elongation > 0) || c.bbox.empty()) return false;
  std::vector<cv::Point> pts;
  cv::findNonZero(c.mask(c.bbox), pts);
  if (pts.empty()) return false;
  const cv::Size2f box = cv::minAreaRect(pts).size;
  const double width_px = std::max(1.0, 2 * largest_inscribed_disc(c.mask(c.bbox)).radius_px);
  return std::max(box.width, box.height) >= fruit.request_strip_elongation * width_px;
}

// Requested target: the candidate whose visible mask contains the pixel,
// not a strip (strip_at_request; a strip is a neighbour at distance 0 in
// nearest_target); nullptr when none does.
const FruitBlob* containing_target(const std::vector<FruitBlob>& candidates, const Eigen::Vector2d& px,
                                   const FruitSegmentationConfig& fruit) {
  const cv::Point p(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
  for (const auto& c : candidates)
    if (p.inside(cv::Rect(0, 0, c.mask.cols, c.mask.rows)) && c.mask.at<uchar>(p) && !strip_at_request(c, fruit))
      return &c;
  return nullptr;
}

// Requested target no candidate contains: the one whose mask comes nearest,
// if within one expected fruit radius at that candidate's depth; nullptr
// when none does. `ratio` (distance / expected radius) starts at the bound a
// nearer candidate of another search must beat.
const FruitBlob* nearest_target(const std::vector<FruitBlob>& candidates, const Eigen::Vector2d& px,
                                const Frame& f, const PipelineConfig& cfg, double& ratio) {
  const FruitBlob* nearest = nullptr;
  for (const auto& c : candidates) {
    const double radius_px = 0.5 * expected_diameter_px(c, cfg, f.K);
    std::vector<cv::Point> pts;
    cv::findNonZero(c.mask(c.bbox), pts);
    double d2 = std::numeric_limits<double>::infinity();
    for (const auto& q : pts) {
      const double dx = q.x + c.bbox.x - px.x(), dy = q.y + c.bbox.y - px.y();
      d2 = std::min(d2, dx * dx + dy * dy);
    }
    const double r = std::sqrt(d2) / radius_px;
    if (r <= ratio) nearest = &c, ratio = r;
  }
  return nearest;
}

const FruitBlob* requested_target(const std::vector<FruitBlob>& candidates, const Eigen::Vector2d& px,
                                  const Frame& f, const PipelineConfig& cfg) {
  if (const FruitBlob* c = containing_target(candidates, px, cfg.fruit)) return c;
  double ratio = 1.0;
  return nearest_target(candidates, px, f, cfg, ratio);
}

// The fruit-sized sphere in the depth whose disc holds the requested pixel
// (fruit_at_pixel.hpp), appended to `candidates`; nullptr when none fits.
const FruitBlob* sphere_at_request(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                   const PipelineConfig& cfg, std::optional<FruitType> type) {
  std::optional<FruitBlob> b =
      fruit_sphere_at(hsv, f.depth_m, f.K, cfg.fruit, type, cv::Point2d(cfg.target_px->x(), cfg.target_px->y()));
  if (!b) return nullptr;
  candidates.push_back(std::move(*b));
  return &candidates.back();
}

// A requested target that no fruit of the frame search holds, in the former
// order (fruit.request_contained_first = false): the frame's nearest within
// one radius was tried already; then the window search's fruit at or nearest
// the pixel, then the sphere. `candidates` becomes the search the target
// comes from.
const FruitBlob* request_nearest_first(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                       const PipelineConfig& cfg, std::optional<FruitType> type, int max_candidates) {
  if (cfg.fruit.request_window_diameters > 0) {
    candidates = segment_fruit_near(hsv, f.depth_m, f.K, cfg.fruit, type,
                                    cv::Point2d(cfg.target_px->x(), cfg.target_px->y()), max_candidates);
    if (const FruitBlob* b = requested_target(candidates, *cfg.target_px, f, cfg)) return b;
  }
  return sphere_at_request(candidates, hsv, f, cfg, type);
}

// A requested target that no fruit of the frame search holds
// (docs/method.md, "A fruit found at the named pixel", the order): a fruit
// that holds the pixel comes first, one of the window's search, then
// (fruit.request_sphere_first) the sphere; only then the nearest fruit of
// either search within one radius, and the sphere when it was not first.
// `candidates` becomes the search the target comes from.
const FruitBlob* request_contained_first(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                         const PipelineConfig& cfg, std::optional<FruitType> type,
                                         int max_candidates) {
  const Eigen::Vector2d& px = *cfg.target_px;
  std::vector<FruitBlob> near;
  if (cfg.fruit.request_window_diameters > 0)
    near = segment_fruit_near(hsv, f.depth_m, f.K, cfg.fruit, type, cv::Point2d(px.x(), px.y()), max_candidates);
  auto from_window = [&](const FruitBlob* b) {
    const size_t i = static_cast<size_t>(b - near.data());
    candidates = std::move(near);
    return &candidates[i];
  };
  if (const FruitBlob* b = containing_target(near, px, cfg.fruit)) return from_window(b);
  if (cfg.fruit.request_sphere_first)
    if (const FruitBlob* b = sphere_at_request(candidates, hsv, f, cfg, type)) return b;
  // Neither search holds the pixel: the nearest fruit of either (a tie goes
  // to the window's).
  double ratio = 1.0;
  const FruitBlob* from_frame = nearest_target(candidates, px, f, cfg, ratio);
  if (const FruitBlob* b = nearest_target(near, px, f, cfg, ratio)) return from_window(b);
  if (from_frame) return from_frame;
  return cfg.fruit.request_sphere_first ? nullptr : sphere_at_request(candidates, hsv, f, cfg, type);
}

// Whether the last search for a fruit runs (pale fruit, docs/method.md).
bool pale_search(const FruitSegmentationConfig& fruit) {
  return fruit.pale_sat_floor_scale > 0 && fruit.pale_sat_floor_scale != 1.0;
}

// The segmentation config with every profile's saturation and value floors
// scaled (the pale and the dark searches below).
FruitSegmentationConfig with_scaled_floors(const FruitSegmentationConfig& fruit, double sat_scale, double val_scale) {
  FruitSegmentationConfig fc = fruit;
  for (FruitProfile* p : {&fc.apple, &fc.lemon, &fc.orange, &fc.apple_yellow, &fc.apple_green, &fc.lemon_green,
                          &fc.orange_green}) {
    p->sat_min *= sat_scale;
    p->val_min *= val_scale;
  }
  return fc;
}

// The segmentation config of that search: every profile's saturation floor
// times fruit.pale_sat_floor_scale.
FruitSegmentationConfig pale_config(const FruitSegmentationConfig& fruit) {
  return with_scaled_floors(fruit, fruit.pale_sat_floor_scale, 1.0);
}

// The dark search (fruit.dark_search, docs/method.md "Dark frames"): in an
// underexposed frame fruit falls under the profiles' value floors, which a
// gain would lift it over with its hue unchanged. The floors' scale is one
// over the brightening gain of the value normalisation (colour_constancy's
// value_percentile, value_target, max_gain), or 0 when it would not
// brighten the frame (no such search).
double dark_floor_scale(const Frame& f, const PipelineConfig& cfg) {
  if (!cfg.fruit.dark_search) return 0;
  ColourConstancyConfig value_only = cfg.colour_constancy;
  value_only.white_balance = false;
  const double gain = colour_constancy_gains(f.bgr, cv::Mat(), value_only).bgr[0];
  return gain > 1.0 ? 1.0 / gain : 0;
}

// The segmentation config of that search: every profile's value floor
// times `scale`.
FruitSegmentationConfig dark_config(const FruitSegmentationConfig& fruit, double scale) {
  return with_scaled_floors(fruit, 1.0, scale);
}

// The central window of `share` of the frame's width and height
// (target.centre_window_share).
cv::Rect central_window(const cv::Size& image, double share) {
  const cv::Size size(static_cast<int>(std::lround(share * image.width)), static_cast<int>(std::lround(share * image.height)));
  return {(image.width - size.width) / 2, (image.height - size.height) / 2, size.width, size.height};
}

// The segmentation config of the search for fruit without depth: the green
// windows only with fruit.depthless_green, their pieces judged by outline.
FruitSegmentationConfig depthless_config(const FruitSegmentationConfig& fruit) {
  FruitSegmentationConfig fc = fruit;
  fc.depthless_pass = true;
  fc.green_cultivars = fruit.green_cultivars && fruit.depthless_green;
  return fc;
}

// The central window's fruits (target.centre_window_share) that no
// frame-wide candidate already covers by half of the smaller mask.
void add_centre_window_fruits(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                              const PipelineConfig& cfg, std::optional<FruitType> type, int max_candidates) {
  const double share = cfg.target.centre_window_share;
  if (!(share > 0)) return;
  const cv::Rect win = central_window(f.bgr.size(), share);
  for (FruitBlob& b : segment_fruit_in_window(hsv, f.depth_m, f.K, cfg.fruit, type, win, max_candidates)) {
    bool covered = false;
    for (const FruitBlob& c : candidates)
      covered = covered || cv::countNonZero(b.mask(b.bbox) & c.mask(b.bbox)) > 0.5 * std::min(b.area_px, c.area_px);
    if (!covered && static_cast<int>(candidates.size()) < kMaxRequestCandidates) candidates.push_back(std::move(b));
  }
}

cv::Point centre_pixel(const cv::Size& image) {
  return {static_cast<int>(std::lround(0.5 * (image.width - 1))), static_cast<int>(std::lround(0.5 * (image.height - 1)))};
}

// Whether some candidate's visible part holds the image centre pixel.
bool centre_held(const std::vector<FruitBlob>& candidates, const cv::Size& image) {
  const cv::Point p = centre_pixel(image);
  for (const FruitBlob& c : candidates)
    if (c.mask.at<uchar>(p)) return true;
  return false;
}

// The depth sphere at the image centre (target.centre_sphere) when no
// candidate's visible part holds the centre pixel, on the centre's own
// evidence floors (target.centre_sphere_*).
void add_centre_sphere(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                       const PipelineConfig& cfg, std::optional<FruitType> type) {
  if (centre_held(candidates, f.bgr.size())) return;
  const cv::Point2d centre(0.5 * (f.bgr.cols - 1), 0.5 * (f.bgr.rows - 1));
  if (std::optional<FruitBlob> b =
          fruit_sphere_at(hsv, f.depth_m, f.K, centre_sphere_config(cfg.fruit, cfg.target), type, centre))
    if (static_cast<int>(candidates.size()) < kMaxRequestCandidates) candidates.push_back(std::move(*b));
}

// Without a named pixel, when no candidate holds the image centre pixel:
// a blob without depth readings (on less than fruit.min_depth_coverage of
// it) that holds it, found in the central window
// (target.centre_window_share) at the depth its size gives. A fruit nearer
// than the sensor's minimum range has no depth, and the fruits found
// elsewhere in the frame, far behind, are not the one the camera is aimed
// at (fruit.depthless_fallback).
void add_depthless_centre_fruit(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                const PipelineConfig& cfg, std::optional<FruitType> type) {
  const double share = cfg.target.centre_window_share;
  if (!cfg.fruit.depthless_fallback || !(share > 0) || candidates.empty() || centre_held(candidates, f.bgr.size())) return;
  const cv::Point p = centre_pixel(f.bgr.size());
  const FruitSegmentationConfig fc = depthless_config(cfg.fruit);
  auto depthless_at_centre = [&](const cv::Rect& w) -> std::optional<FruitBlob> {
    for (FruitBlob& b : segment_fruit_in_window(hsv, f.depth_m, f.K, fc, type, w, cfg.fruit.max_candidates))
      if (b.mask.at<uchar>(p) &&
          cv::countNonZero(b.mask(b.bbox) & (f.depth_m(b.bbox) > cfg.fruit.min_depth_m)) < cfg.fruit.min_depth_coverage * b.area_px)
        return std::move(b);
    return std::nullopt;
  };
  std::optional<FruitBlob> b = depthless_at_centre(central_window(f.bgr.size(), share));
  if (!b) return;
  // A fruit that near may be larger than the window: once more in a window
  // of three times the blob's extent around it.
  const int ext = std::max(b->bbox.width, b->bbox.height);
  const cv::Rect around(b->bbox.x + b->bbox.width / 2 - 3 * ext / 2, b->bbox.y + b->bbox.height / 2 - 3 * ext / 2, 3 * ext, 3 * ext);
  if (std::optional<FruitBlob> whole = depthless_at_centre(around); whole && whole->area_px > b->area_px) b = std::move(whole);
  candidates.push_back(std::move(*b));
}

// Sec. IV-A again when the search with depth finds nothing: ripe-coloured
// blobs without any depth reading, at the depth their size gives
// (fruit.depthless_fallback).
std::vector<FruitBlob> segment_fruit_without_depth(const cv::Mat& hsv, const Frame& f, const PipelineConfig& cfg,
                                                   std::optional<FruitType> type, int max_candidates) {
  return segment_fruit_candidates(hsv, f.depth_m, f.K, depthless_config(cfg.fruit), type, max_candidates);
}

// No fruit is a branch: the target's pixels and every fruit-shaped candidate's.
cv::Mat branch_exclusion(const FruitBlob& target, const std::vector<FruitBlob>& candidates, const Frame& f,
                         const PipelineConfig& cfg) {
  return fruit_pixels_for_branches(target, candidates, f.K, cfg.fruit, cfg.branch.fruit_min_inscribed_diameters);
}

}  // namespace

PipelineResult run_pipeline(const Frame& f, const PipelineConfig& cfg, const CompletionEstimator& completion) {
  if (f.bgr.empty() || f.bgr.type() != CV_8UC3) throw std::invalid_argument("run_pipeline: bgr must be CV_8UC3");
  if (f.depth_m.type() != CV_32FC1 || f.depth_m.size() != f.bgr.size())
    throw std::invalid_argument("run_pipeline: depth_m must be CV_32FC1 of the image's size");
  if (!f.K.valid()) throw std::invalid_argument("run_pipeline: invalid intrinsics");

  PipelineResult r;
  StageClock clock(r);
  cv::Mat hsv;
  cv::cvtColor(f.bgr, hsv, cv::COLOR_BGR2HSV);

  // Sec. IV-A: the visible fruit M and its depth D_f.
  const std::optional<FruitType> type = cfg.fruit_type;
  // A requested target may be any fruit in view, not only the best ranked.
  const int max_candidates = cfg.target_px ? kMaxRequestCandidates : std::max(1, cfg.fruit.max_candidates);
  // A requested target: the frame's fruits first; when none is at the
  // pixel, the fruits of a window around it, whose histograms are the
  // fruit's there (fruit.request_window_diameters).
  std::vector<FruitBlob> candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, cfg.fruit, type, max_candidates);
  if (!cfg.target_px) add_centre_window_fruits(candidates, hsv, f, cfg, type, max_candidates);
  if (!cfg.target_px && cfg.target.centre_depthless) add_depthless_centre_fruit(candidates, hsv, f, cfg, type);
  const size_t colour_found = candidates.size();
  if (!cfg.target_px && cfg.target.centre_sphere) add_centre_sphere(candidates, hsv, f, cfg, type);
  if (!cfg.target_px && candidates.empty() && cfg.fruit.depthless_fallback)
    candidates = segment_fruit_without_depth(hsv, f, cfg, type, max_candidates);
  if (!cfg.target_px && candidates.empty() && pale_search(cfg.fruit))
    candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, pale_config(cfg.fruit), type, max_candidates);
  if (!cfg.target_px && candidates.empty())
    if (const double dark = dark_floor_scale(f, cfg); dark > 0)
      candidates = segment_fruit_candidates(hsv, f.depth_m, f.K, dark_config(cfg.fruit, dark), type, max_candidates);
  clock.lap("fruit_segmentation");
  r.target_source = cfg.target_px ? TargetSource::Request : TargetSource::Auto;
  const FruitBlob* blob = nullptr;
  // The target's mask grown on its surface in the depth (fruit.surface_grow)
  // and cut of its thin appendages (fruit.appendages), kept here so that
  // blob may point at it.
  std::list<FruitBlob> grown;
  auto refined_mask = [&](const FruitBlob* b) {
    if (cfg.fruit.surface_grow.enabled) {
      grown.push_back(grow_on_surface(*b, f.depth_m, f.K, cfg.fruit, candidates, cfg.fruit.surface_grow));
      b = &grown.back();
    }
    if (cfg.fruit.appendages.disc_diameters > 0) {
      grown.push_back(prune_appendages(*b, f.K, cfg.fruit, cfg.fruit.appendages));
      b = &grown.back();
    }
    return b;
  };
  std::optional<FruitEstimate> analysed;  // the full analysis of blob, when done in the choice
  bool lines_found = false;               // the frame's lines are in r.lines already
  if (cfg.target_px) {
    // A fruit of the window search that holds the pixel comes before a
    // neighbour of the frame search beside it (fruit.request_contained_first).
    blob = cfg.fruit.request_contained_first ? containing_target(candidates, *cfg.target_px, cfg.fruit)
                                             : requested_target(candidates, *cfg.target_px, f, cfg);
  } else if (candidates.size() == 1) {
    blob = &candidates.front();
  } else if (!candidates.empty()) {
    std::vector<RankedCandidate> ranked = rank_candidates(candidates, f, cfg, colour_found);
    const RankedCandidate* best = best_ranked(ranked, cfg.target.occluded_first);
    blob = best->blob;
    const FruitBlob* first = blob;
    if (cfg.target.branch_weight != 1.0 && !cfg.target.occluded_first) {
      // The lines, found exactly as for the best-ranked fruit, may move the
      // choice to a fruit a branch hides (step 5).
      clock.lap("target_choice");
      blob = refined_mask(blob);
      analysed = analyse_fruit(*blob, f, cfg, completion);
      clock.lap("completion_view_gradient");
      if (analysed->occluded || cfg.always_detect_lines) {
        detect_lines(r, hsv, f, branch_exclusion(*blob, candidates, f, cfg),
                     analysed->center_m.z() + cfg.branch.max_depth_behind_fruit_m, cfg, clock);
        lines_found = true;
        weight_by_branches(ranked, r.lines, f.K, cfg.target);
        best = best_ranked(ranked, false);
        if (best->blob != first) blob = best->blob, analysed.reset();
      }
    }
  }
  if (cfg.target_px && !blob)
    blob = cfg.fruit.request_contained_first ? request_contained_first(candidates, hsv, f, cfg, type, max_candidates)
                                             : request_nearest_first(candidates, hsv, f, cfg, type, max_candidates);
  if (cfg.target_px && !blob && cfg.fruit.depthless_fallback) {
    candidates = segment_fruit_without_depth(hsv, f, cfg, type, kMaxRequestCandidates);
    blob = requested_target(candidates, *cfg.target_px, f, cfg);
  }
  if (cfg.target_px && !blob && pale_search(cfg.fruit)) {
    PipelineConfig pc = cfg;
    pc.fruit = pale_config(cfg.fruit);
    blob = request_contained_first(candidates, hsv, f, pc, type, max_candidates);
  }
  if (cfg.target_px && !blob)
    if (const double dark = dark_floor_scale(f, cfg); dark > 0) {
      PipelineConfig dc = cfg;
      dc.fruit = dark_config(cfg.fruit, dark);
      blob = request_contained_first(candidates, hsv, f, dc, type, max_candidates);
    }
  clock.lap("target_choice");
  if (!blob) {
    r.status = Status::NoFruit;
    if (cfg.always_detect_lines) detect_lines(r, hsv, f, cv::Mat(), cfg.fruit.max_depth_m, cfg, clock);
    clock.finish();
    return r;
  }
  if (!analysed) blob = refined_mask(blob);
  const FruitEstimate fruit = analysed ? *analysed : analyse_fruit(*blob, f, cfg, completion);
  clock.lap("completion_view_gradient");
  r.fruit = fruit;
  const double z_c = fruit.center_m.z();
  const double z_vis = fruit.visible_depth_m;

  // Sec. V-B, Algorithm 1: branch lines (also for an unoccluded fruit, so
  // that every frame reports the branches it sees).
  if (lines_found) {
    // Found to the bound of the best-ranked fruit: keep the lines the
    // target's bound lets through (their nearer end within it; all of them
    // when the target is that fruit).
    const double z_max = z_c + cfg.branch.max_depth_behind_fruit_m;
    std::vector<Segment3D> kept;
    for (const Segment3D& s : r.lines)
      if (std::min(s.p0_m.z(), s.p1_m.z()) < z_max) kept.push_back(s);
    r.lines = std::move(kept);
  } else if (fruit.occluded || cfg.always_detect_lines) {
    detect_lines(r, hsv, f, branch_exclusion(*blob, candidates, f, cfg), z_c + cfg.branch.max_depth_behind_fruit_m,
                 cfg, clock);
  }

  // Sec. VI, Algorithm 2 and the push action.
  const Eigen::Vector2d o_f = fruit.view_gradient;
  const int best = decide_push_line(r.lines, fruit.frustum, o_f, f.K, cfg.line_decision);
  if (!fruit.occluded) {
    r.status = Status::NotOccluded;
  } else if (best < 0) {
    r.status = Status::NoBranch;
    r.no_branch_reason = diagnose_no_branch(fruit, f.depth_m, r.lines);
  } else {
    const double d_push = push_distance(blob->mask, z_vis, f.K);
    const Segment3D& line = r.lines[static_cast<size_t>(best)];
    const Eigen::Vector2d dir = push_image_direction(line, fruit.center_px, o_f, f.K, cfg.push);
    r.push = plan_push(line, best, fruit.frustum, dir, d_push, f.K, cfg.push);
    r.status = Status::Ok;
  }
  clock.lap("line_decision_push");
  clock.finish();
  return r;
}

}  // namespace pushview
