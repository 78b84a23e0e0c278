// The whole method of the paper as one call (see pipeline.hpp): Sec. IV-A
// (fruit_candidates), the target (target_choice), Sec. IV-B to VI-A
// (fruit_analysis), Sec. V-B and Algorithm 1 (branch_lines), Algorithm 2 and
// the push action (line_decision, push_action); docs/method.md, "Stages".
#include "pipeline/pipeline.hpp"

#include <list>
#include <optional>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/branch_lines.hpp"
#include "pipeline/fruit_analysis.hpp"
#include "pipeline/fruit_appendages.hpp"
#include "pipeline/fruit_candidates.hpp"
#include "pipeline/fruit_surface_grow.hpp"
#include "pipeline/line_decision.hpp"
#include "pipeline/no_branch_reason.hpp"
#include "pipeline/push_action.hpp"
#include "pipeline/stage_clock.hpp"
#include "pipeline/target_choice.hpp"

namespace pushview {
namespace {

// The target's visible mask grown on its surface in the depth
// (fruit.surface_grow) and cut of its thin appendages (fruit.appendages);
// the refined blobs are kept here, so that pointers to them stay valid.
class RefinedMasks {
 public:
  RefinedMasks(const Frame& f, const PipelineConfig& cfg, const std::vector<FruitBlob>& candidates)
      : f_(f), cfg_(cfg), candidates_(candidates) {}
  const FruitBlob* refine(const FruitBlob* b) {
    if (cfg_.fruit.surface_grow.enabled) {
      grown_.push_back(grow_on_surface(*b, f_.depth_m, f_.K, cfg_.fruit, candidates_, cfg_.fruit.surface_grow));
      b = &grown_.back();
    }
    if (cfg_.fruit.appendages.disc_diameters > 0) {
      grown_.push_back(prune_appendages(*b, f_.K, cfg_.fruit, cfg_.fruit.appendages));
      b = &grown_.back();
    }
    return b;
  }

 private:
  const Frame& f_;
  const PipelineConfig& cfg_;
  const std::vector<FruitBlob>& candidates_;  // as they are when refine runs
  std::list<FruitBlob> grown_;
};

// The chosen target; `analysed` when the choice analysed it already (its
// blob then refined), `lines_found` when the frame's lines are in the result.
struct Choice {
  const FruitBlob* blob = nullptr;
  std::optional<FruitEstimate> analysed;
  bool lines_found = false;
};

// Without a named pixel (docs/method.md, "Target choice"): the best-ranked
// candidate (steps 3 and 4); then the lines, found exactly as for that
// fruit, may move the choice to a fruit a branch hides (step 5).
Choice choose_auto_target(PipelineResult& r, const FruitCandidates& found, const cv::Mat& hsv, const Frame& f,
                          const PipelineConfig& cfg, const CompletionEstimator& completion, RefinedMasks& refined,
                          StageClock& clock) {
  const std::vector<FruitBlob>& candidates = found.blobs;
  Choice c;
  if (candidates.size() <= 1) {
    if (!candidates.empty()) c.blob = &candidates.front();
    return c;
  }
  std::vector<RankedCandidate> ranked = rank_candidates(candidates, f, cfg, found.colour_found);
  const RankedCandidate* best = best_ranked(ranked, cfg.target.occluded_first);
  c.blob = best->blob;
  r.candidates = candidate_scores(ranked, c.blob);
  if (cfg.target.branch_weight == 1.0 || cfg.target.occluded_first) return c;
  const FruitBlob* first = c.blob;
  clock.lap("target_choice");
  c.blob = refined.refine(c.blob);
  c.analysed = analyse_fruit(*c.blob, f, cfg, completion);
  clock.lap("completion_view_gradient");
  if (!c.analysed->occluded && !cfg.always_detect_lines) return c;
  detect_lines(r, hsv, f, branch_exclusion(*c.blob, candidates, f, cfg),
               c.analysed->center_m.z() + cfg.branch.max_depth_behind_fruit_m, cfg, clock);
  c.lines_found = true;
  weight_by_branches(ranked, r.lines, f.K, cfg.target);
  best = best_ranked(ranked, false);
  r.candidates = candidate_scores(ranked, best->blob);
  if (best->blob != first) c.blob = best->blob, c.analysed.reset();
  return c;
}

// Sec. V-B, Algorithm 1: the target's lines (also for an unoccluded fruit,
// with always_detect_lines, so that every frame reports the branches it
// sees). Lines found during the choice were bounded by the best-ranked
// fruit's depth: the target keeps those whose nearer end is within its own
// bound (all of them when it is that fruit).
void target_lines(PipelineResult& r, const Choice& choice, const FruitBlob& blob,
                  const std::vector<FruitBlob>& candidates, const cv::Mat& hsv, const Frame& f,
                  const PipelineConfig& cfg, StageClock& clock) {
  const FruitEstimate& fruit = *r.fruit;
  const double z_max = fruit.center_m.z() + cfg.branch.max_depth_behind_fruit_m;
  if (choice.lines_found) {
    std::vector<Segment3D> kept;
    for (const Segment3D& s : r.lines)
      if (std::min(s.p0_m.z(), s.p1_m.z()) < z_max) kept.push_back(s);
    r.lines = std::move(kept);
  } else if (fruit.occluded || cfg.always_detect_lines) {
    detect_lines(r, hsv, f, branch_exclusion(blob, candidates, f, cfg), z_max, cfg, clock);
  }
}

// Sec. VI, Algorithm 2 and the push action, and the status.
void decide_push(PipelineResult& r, const FruitBlob& blob, const Frame& f, const PipelineConfig& cfg) {
  const FruitEstimate& fruit = *r.fruit;
  const Eigen::Vector2d o_f = fruit.view_gradient;
  const int best = decide_push_line(r.lines, fruit.frustum, o_f, f.K, cfg.line_decision);
  if (!fruit.occluded) {
    r.status = Status::NotOccluded;
  } else if (best < 0) {
    r.status = Status::NoBranch;
    r.no_branch_reason = diagnose_no_branch(fruit, f.depth_m, r.lines);
  } else {
    const double d_push = push_distance(blob.mask, fruit.visible_depth_m, f.K);
    const Segment3D& line = r.lines[static_cast<size_t>(best)];
    const Eigen::Vector2d dir = push_image_direction(line, fruit.center_px, o_f, f.K, cfg.push);
    r.push = plan_push(line, best, fruit.frustum, dir, d_push, f.K, cfg.push);
    r.status = Status::Ok;
  }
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

  // Sec. IV-A: the visible fruits M and their depths D_f. A requested
  // target may be any fruit in view, not only the best ranked.
  const std::optional<FruitType> type = cfg.fruit_type;
  const int max_candidates = cfg.target_px ? kMaxRequestCandidates : std::max(1, cfg.fruit.max_candidates);
  FruitCandidates found = find_fruit_candidates(hsv, f, cfg, type, max_candidates);
  clock.lap("fruit_segmentation");

  // The target: the caller's, or the documented rule's.
  r.target_source = cfg.target_px ? TargetSource::Request : TargetSource::Auto;
  RefinedMasks refined(f, cfg, found.blobs);
  const Choice choice =
      cfg.target_px ? Choice{requested_fruit(found.blobs, hsv, f, cfg, type, max_candidates), std::nullopt, false}
                    : choose_auto_target(r, found, hsv, f, cfg, completion, refined, clock);
  clock.lap("target_choice");
  if (!choice.blob) {
    r.status = Status::NoFruit;
    if (cfg.always_detect_lines) detect_lines(r, hsv, f, cv::Mat(), cfg.fruit.max_depth_m, cfg, clock);
    clock.finish();
    return r;
  }

  // Sec. IV-B to VI-A: completion, view gradient, centre, size, frustum.
  const FruitBlob* blob = choice.analysed ? choice.blob : refined.refine(choice.blob);
  r.fruit = choice.analysed ? *choice.analysed : analyse_fruit(*blob, f, cfg, completion);
  clock.lap("completion_view_gradient");

  target_lines(r, choice, *blob, found.blobs, hsv, f, cfg, clock);
  decide_push(r, *blob, f, cfg);
  clock.lap("line_decision_push");
  clock.finish();
  return r;
}

}  // namespace pushview
