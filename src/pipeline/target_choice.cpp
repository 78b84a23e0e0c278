// The target rule of docs/method.md, "Target choice" (see target_choice.hpp).
#include "pipeline/target_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "pipeline/components.hpp"
#include "pipeline/ellipse_completion.hpp"
#include "pipeline/fruit_analysis.hpp"
#include "pipeline/fruit_at_pixel.hpp"
#include "pipeline/fruit_candidates.hpp"
#include "pipeline/line_decision.hpp"

namespace pushview {
namespace {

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

}  // namespace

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
      rc.at_border = at_border;
      if (at_border) rc.score *= tc.border_weight;
      rc.holds_centre = out.size() < colour_found && c.mask.at<uchar>(centre_px);
      if (rc.holds_centre) rc.score *= tc.centre_weight;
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

void weight_by_branches(std::vector<RankedCandidate>& ranked, const std::vector<Segment3D>& lines,
                        const Intrinsics& K, const TargetChoiceConfig& tc) {
  for (auto& c : ranked)
    if (c.quick.occluded &&
        hidden_pixels_crossed(lines, c.quick, K) >= tc.branch_min_cross_diameters * c.quick.size_px.maxCoeff())
      c.score *= tc.branch_weight, c.branch_crossed = true;
}

std::vector<CandidateScore> candidate_scores(const std::vector<RankedCandidate>& ranked, const FruitBlob* chosen) {
  std::vector<CandidateScore> out;
  for (const RankedCandidate& c : ranked) {
    CandidateScore s;
    s.type = c.blob->type;
    s.type_known = c.blob->type_known;
    s.bbox = c.blob->bbox;
    s.area_px = c.blob->area_px;
    s.depth_m = c.blob->depth_median_m;
    s.center_px = c.quick.center_px;
    s.occlusion_ratio = c.quick.occlusion_ratio;
    s.occluded = c.quick.occluded;
    s.at_border = c.at_border;
    s.holds_centre = c.holds_centre;
    s.branch_crossed = c.branch_crossed;
    s.score = c.score;
    s.chosen = c.blob == chosen;
    out.push_back(s);
  }
  return out;
}

const FruitBlob* requested_fruit(std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                                 const PipelineConfig& cfg, std::optional<FruitType> type, int max_candidates) {
  // A fruit of the window search that holds the pixel comes before a
  // neighbour of the frame search beside it (fruit.request_contained_first).
  const bool contained_first = cfg.fruit.request_contained_first;
  const FruitBlob* blob = contained_first ? containing_target(candidates, *cfg.target_px, cfg.fruit)
                                          : requested_target(candidates, *cfg.target_px, f, cfg);
  if (!blob)
    blob = contained_first ? request_contained_first(candidates, hsv, f, cfg, type, max_candidates)
                           : request_nearest_first(candidates, hsv, f, cfg, type, max_candidates);
  if (!blob && cfg.fruit.depthless_fallback) {
    candidates = segment_fruit_without_depth(hsv, f, cfg, type, kMaxRequestCandidates);
    blob = requested_target(candidates, *cfg.target_px, f, cfg);
  }
  if (!blob && pale_search(cfg.fruit)) {
    PipelineConfig pc = cfg;
    pc.fruit = pale_config(cfg.fruit);
    blob = request_contained_first(candidates, hsv, f, pc, type, max_candidates);
  }
  if (!blob)
    if (const double dark = dark_floor_scale(f, cfg); dark > 0) {
      PipelineConfig dc = cfg;
      dc.fruit = dark_config(cfg.fruit, dark);
      blob = request_contained_first(candidates, hsv, f, dc, type, max_candidates);
    }
  return blob;
}

}  // namespace pushview
