// The three files of a bench directory (docs/format.md, "Benchmark
// output"): report.html, metrics.csv and metrics.json, written atomically
// from the per-scene scores alone, so that a bench and a merge of shards
// (bench_merge.hpp) write them the same way. The report's per-scene images
// are read back from the scene directories where the bench wrote them
// (scene_images_dir), only for the scenes that get a card: the worst
// failures and a sample (bench_scenes.hpp, in_report_sample).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "bench/bench_output.hpp"
#include "metrics/scores.hpp"

namespace pushview {

// The per-scene image files a bench leaves in OUT/<id>/ for the report.
inline constexpr const char* kOverlayFile = "report_overlay.jpg";
inline constexpr const char* kView3dFile = "report_view3d.jpg";
inline constexpr const char* kImageNoteFile = "report_note.txt";

struct BenchFiles {
  std::string out_dir;
  const std::vector<SceneScore>* scenes = nullptr;  // sorted by id; not owned (one copy in a large bench)
  std::vector<std::string> image_dirs;  // per scene: the bench directory holding <id>/report_*.jpg
  Summary summary;                      // summarize(scenes)
  BenchMeta meta;
  int dataset_scenes = 0;               // for the report sample
  int report_sample = 48;               // scenes shown with images besides the failures
  int report_failure_cards = 40;        // worst failures shown with images
  bool report = true;
};

// Seconds spent here, for the time split.
struct OutputTimes {
  double charts = 0, report_html = 0, metrics_files = 0;
};

// Writes report.html (when f.report), metrics.csv and metrics.json; `split`
// turns the seconds spent so far into the time split written (called before
// each file). Returns the report path ("" when none).
std::string write_bench_files(const BenchFiles& f, const std::function<TimeSplit(const OutputTimes&)>& split);

}  // namespace pushview
