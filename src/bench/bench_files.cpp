// Implements write_bench_files (bench_files.hpp): charts, then the report
// HTML with the chosen scenes' images read back from disk, then
// metrics.csv and metrics.json (last, with the final time split).
#include "bench/bench_files.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "bench/bench_scenes.hpp"
#include "dataset/atomic_write.hpp"
#include "report/report_html.hpp"
#include "report/report_render.hpp"

namespace pushview {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string read_if_there(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The cards of the report: the worst failures and the sample, with their
// images; every other scene keeps its table row only.
std::vector<SceneImages> report_cards(const BenchFiles& f, std::string& note) {
  const std::vector<SceneScore>& scenes = *f.scenes;
  std::vector<SceneImages> images(scenes.size());
  std::vector<bool> chosen(scenes.size(), false);
  const auto fails = failure_list(scenes);
  for (size_t n = 0; n < fails.size() && n < size_t(std::max(0, f.report_failure_cards)); ++n) chosen[fails[n].first] = true;
  size_t cards = 0;
  for (size_t i = 0; i < scenes.size(); ++i) {
    chosen[i] = chosen[i] || in_report_sample(scenes[i].id, f.dataset_scenes, f.report_sample);
    images[i].card = chosen[i];
    if (!chosen[i]) continue;
    ++cards;
    if (i >= f.image_dirs.size() || f.image_dirs[i].empty()) continue;
    const fs::path dir = fs::path(f.image_dirs[i]) / scenes[i].id;
    images[i].overlay_jpg = read_if_there(dir / kOverlayFile);
    images[i].view3d_jpg = read_if_there(dir / kView3dFile);
    images[i].note = read_if_there(dir / kImageNoteFile);
  }
  if (cards < scenes.size())
    note = "Cards for " + std::to_string(cards) + " of " + std::to_string(scenes.size()) +
           " scenes: the " + std::to_string(f.report_failure_cards) + " worst failures and a sample of about " +
           std::to_string(f.report_sample) + " scenes (chosen by a hash of the id); every scene has its row in the "
           "table above.";
  return images;
}

}  // namespace

std::string write_bench_files(const BenchFiles& f, const std::function<TimeSplit(const OutputTimes&)>& split) {
  if (!f.scenes) throw std::invalid_argument("write_bench_files: no scenes");
  const std::vector<SceneScore>& scenes = *f.scenes;
  OutputTimes t;
  std::string report_path;
  if (f.report) {
    ReportInput rep;
    std::vector<std::vector<std::pair<std::string, double>>> timings;
    for (const auto& s : scenes)
      if (s.scored && s.status != "error") timings.push_back(s.timings_ms);
    rep.mean_timings_ms = metrics::mean_timings(timings);
    auto t0 = Clock::now();
    try {
      rep.plots = render_report_plots(scenes, rep.mean_timings_ms);
    } catch (const std::exception& e) {
      rep.plots.note = std::string("charts: ") + e.what();
      spdlog::warn("report charts failed: {}", e.what());
    }
    t.charts = seconds_since(t0);
    t0 = Clock::now();
    rep.scenes_dir = f.meta.scenes_dir;
    rep.images = report_cards(f, rep.cards_note);
    rep.time_split_s = split(t);  // provisional, for the report
    rep.meta = bench_metrics_head(scenes, f.summary, rep.time_split_s, f.meta);
    report_path = (fs::path(f.out_dir) / "report.html").string();
    write_stream_atomic(report_path, [&](std::ostream& out) { write_report_html(out, rep, scenes); });
    t.report_html = seconds_since(t0);
  }
  auto t0 = Clock::now();
  split(t);
  write_file_atomic((fs::path(f.out_dir) / "metrics.csv").string(), bench_metrics_csv(scenes));
  t.metrics_files = seconds_since(t0);
  const TimeSplit final_split = split(t);
  write_stream_atomic((fs::path(f.out_dir) / "metrics.json").string(), [&](std::ostream& out) {
    write_bench_metrics_json(out, scenes, f.summary, final_split, f.meta);
  });
  return report_path;
}

}  // namespace pushview
