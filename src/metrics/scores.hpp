// Per-scene scores of one bench run, their summary (the contract's
// `summary` object of metrics.json), groupings (by fruit, lighting,
// visible-fraction bin) and their JSON form, shared by bench, report, gate
// and compare.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "metrics/metrics.hpp"

namespace pushview {

// One completion estimator's result on one scene (the primary estimator of
// the run first, then each --also-completion one).
struct EstimatorScore {
  std::string name;
  double completion_iou = 0.0, hidden_iou = 0.0;
  bool target_hit = false;
  std::optional<double> size_error;     // fraction; only with a target hit
  std::optional<double> completion_ms;  // the pipeline's completion stage
  double total_ms = 0.0;                // the whole pipeline run
  std::string error;                    // non-empty when that run threw
};

struct SceneScore {
  std::string id;
  std::string error;    // non-empty: the scene failed (load or pipeline), with the reason
  bool scored = false;  // ground truth loaded: counted in the summary (a pipeline
                        // failure scores as no_fruit with no lines)
  std::string fruit, lighting;
  double visible_fraction = 0.0;
  std::string status;  // pipeline status, "error" when it threw, "" when it did not run
  std::string no_branch_reason;  // with status no_branch: the result's no_branch_reason
  double completion_iou = 0.0, hidden_iou = 0.0;
  bool target_hit = false;
  std::optional<double> size_error;  // fraction; only with a target hit
  metrics::LineCounts lines;
  metrics::Plausibility plausibility;
  std::optional<double> push_outcome;           // after − before (scenes with push_model)
  std::optional<metrics::SimulatedPush> push_sim;  // the simulator's before/after
  std::vector<std::pair<std::string, double>> timings_ms;
  std::vector<EstimatorScore> estimators;
};

// The contract's summary: line recall/precision pooled, the rest means over
// the scenes they apply to; nullopt when no scene applies.
struct Summary {
  int scenes = 0;  // scored scenes
  std::optional<double> completion_iou, hidden_iou, line_recall, line_precision, push_plausibility,
      target_hit_rate, size_mape, push_outcome;
};

Summary summarize(const std::vector<SceneScore>& scenes);
// The same over scenes held elsewhere (a resample holds a scene many times).
Summary summarize(const std::vector<const SceneScore*>& scenes);
// The contract's summary metric names, in the contract's order.
const std::vector<std::string>& summary_metric_names();
// True for the metrics where smaller is better (size_mape); the gate and the
// compare page read deltas the other way round for them.
bool lower_is_better(const std::string& name);
std::optional<double> summary_value(const Summary& s, const std::string& name);

// Visible-fraction bins of the report: [0,0.2), [0.2,0.45), [0.45,0.7), [0.7,1.0].
const std::vector<std::string>& visible_bins();
std::string visible_bin(double visible_fraction);

enum class GroupBy { Fruit, Lighting, VisibleBin };
const char* to_string(GroupBy g);
// Scored scenes grouped by key, each group summarised; groups in a stable
// order (bins in order, names sorted).
std::vector<std::pair<std::string, Summary>> group_summaries(const std::vector<SceneScore>& scenes, GroupBy by);
std::string group_key(const SceneScore& s, GroupBy by);

// Means of one estimator over a set of scenes (scenes it ran on).
struct EstimatorSummary {
  std::string name;
  int scenes = 0;
  double completion_iou = 0.0, hidden_iou = 0.0;
  std::optional<double> target_hit_rate, size_mape;
  std::optional<double> completion_ms, total_ms;  // mean latency per frame
};
std::vector<std::string> estimator_names(const std::vector<SceneScore>& scenes);
EstimatorSummary summarize_estimator(const std::vector<SceneScore>& scenes, const std::string& name,
                                     const std::function<bool(const SceneScore&)>& keep = nullptr);

// JSON forms (metrics.json). Optional values are written as null.
nlohmann::json summary_to_json(const Summary& s);
nlohmann::json scene_to_json(const SceneScore& s);
SceneScore scene_from_json(const nlohmann::json& j);

}  // namespace pushview
