// report.html of a bench run: one self-contained file (images as base64 data
// URIs, inline CSS and a few lines of inline JS to sort tables): headline
// scores, tables by fruit / lighting / visible-fraction bin, the VTK plots,
// the completion estimators side by side, a failures section (worst
// first, with reasons) and one card per scene (2D overlay + 3D view).
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/scores.hpp"

namespace pushview {

struct SceneImages {
  std::string overlay_jpg;  // JPEG bytes, "" when none
  std::string view3d_jpg;
  std::string note;         // why an image is missing
  bool card = true;         // false: the scene has a table row but no card (large benches)
};

struct ReportPlots {  // PNG bytes, "" when not rendered
  std::string iou_vs_visible, recall_by_lighting, stage_times, estimators_by_bin;
  std::string note;
};

struct ReportInput {
  std::string title = "PushView benchmark";
  std::string scenes_dir;
  std::vector<SceneImages> images;  // parallel to the scenes (may be shorter)
  std::string cards_note;           // how the scenes with a card were chosen, "" when all have one
  std::vector<std::pair<std::string, double>> mean_timings_ms;
  std::vector<std::pair<std::string, double>> time_split_s;  // bench parts, seconds
  ReportPlots plots;
  nlohmann::json meta;  // {"versions":..., "machine":..., "time_split_s":..., "config": ...}
};

// Why a scene is listed among the failures ("" when it is not) and how bad
// it is (larger is worse).
std::string failure_reason(const SceneScore& s, double* badness = nullptr);
// Failed and poorly scored scenes, worst first: (index into scenes, reason).
std::vector<std::pair<size_t, std::string>> failure_list(const std::vector<SceneScore>& scenes);
// Tables with more rows than this are collapsed (<details>) in the report.
constexpr size_t kReportOpenTableRows = 100;

// Writes the report to `out` as it is made; `scenes` are passed apart from
// `in`, so that a large bench keeps one copy of them and none of the text.
void write_report_html(std::ostream& out, const ReportInput& in, const std::vector<SceneScore>& scenes);

}  // namespace pushview
