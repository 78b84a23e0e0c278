// metrics.json, metrics.csv and the summary file of a bench run
// (bench_output.hpp), built as JSON values; metrics.json's per-scene list
// is dumped scene by scene.
#include "bench/bench_output.hpp"

#include <cmath>
#include <cstdio>

#include "bench/bench.hpp"
#include "bench/machine_info.hpp"
#include "metrics/bootstrap.hpp"
#include "core/input_error.hpp"

namespace pushview {

using json = nlohmann::ordered_json;  // keeps the keys in the order written

namespace {

double r3(double x) { return std::round(x * 1000.0) / 1000.0; }

json time_split_json(const TimeSplit& t) {
  json j = json::object();
  for (const auto& [k, v] : t) j[k] = r3(v);
  return j;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return o + "\"";
}

std::string csv_num(const std::optional<double>& v) {
  if (!v) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

}  // namespace

TimeSplit time_split(const BenchTimes& t) {
  return {{"load_scenes", t.load_cpu},
          {"pipeline", t.pipeline_cpu},
          {"pipeline_also_completion", t.pipeline_alt_cpu},
          {"metrics", t.metrics_cpu},
          {"push_sim", t.push_sim},
          {"write_results", t.write_cpu},
          {"overlays_2d", t.overlay_cpu},
          {"views_3d", t.view3d},
          {"charts", t.charts},
          {"report_html", t.report_html},
          {"metrics_files", t.outputs},
          {"total_pipeline", t.pipeline_cpu + t.pipeline_alt_cpu},
          {"total_metrics", t.metrics_cpu + t.push_sim},
          {"total_rendering", t.overlay_cpu + t.view3d + t.charts + t.report_html},
          {"total_files", t.load_cpu + t.write_cpu + t.outputs},
          {"parallel_stage_wall", t.parallel_wall},
          {"wall_total", t.wall_total}};
}

BenchMeta bench_meta(const BenchOptions& opt) {
  BenchMeta m;
  m.scenes_dir = opt.scenes_dir;
  m.jobs = opt.jobs;
  m.target = to_string(opt.target);
  m.config = run_config_json(opt.config);
  return m;
}

json bench_metrics_head(const std::vector<SceneScore>& scenes, const Summary& summary, const TimeSplit& times,
                        const BenchMeta& meta) {
  json j;
  j["format"] = "pushview-metrics/1";
  j["summary"] = json(summary_to_json(summary));
  // How far each summary figure would move on another draw of scenes
  // (metrics/bootstrap.hpp): [low, high] of the 95% percentile interval.
  json ci = json::object();
  for (const auto& [m, iv] : summary_intervals(scenes)) ci[m] = {r3(iv.lo), r3(iv.hi)};
  j["summary_ci95"] = ci;
  int failed = 0;
  for (const auto& s : scenes) failed += s.error.empty() ? 0 : 1;
  j["scenes_total"] = scenes.size();
  j["scenes_failed"] = failed;
  j["scenes_dir"] = meta.scenes_dir;
  j["jobs"] = meta.jobs;
  j["target"] = meta.target;
  if (meta.shard) j["shard"] = shard_json(*meta.shard);
  std::vector<std::vector<std::pair<std::string, double>>> timings;
  for (const auto& s : scenes)
    if (s.scored && s.status != "error") timings.push_back(s.timings_ms);
  json tm = json::object();
  for (const auto& [k, v] : metrics::mean_timings(timings)) tm[k] = r3(v);
  j["timings_ms_mean"] = tm;
  json es = json::array();
  for (const auto& name : estimator_names(scenes)) {
    const EstimatorSummary e = summarize_estimator(scenes, name);
    json bins = json::object();
    for (const auto& bin : visible_bins()) {
      const EstimatorSummary b =
          summarize_estimator(scenes, name, [&](const SceneScore& s) { return visible_bin(s.visible_fraction) == bin; });
      if (b.scenes > 0) bins[bin] = {{"scenes", b.scenes}, {"completion_iou", b.completion_iou}, {"hidden_iou", b.hidden_iou}};
    }
    es.push_back({{"name", name},
                  {"scenes", e.scenes},
                  {"completion_iou", e.completion_iou},
                  {"hidden_iou", e.hidden_iou},
                  {"completion_ms", e.completion_ms ? json(r3(*e.completion_ms)) : json(nullptr)},
                  {"total_ms", e.total_ms ? json(r3(*e.total_ms)) : json(nullptr)},
                  {"by_visible_fraction", bins}});
  }
  j["estimators"] = es;
  j["time_split_s"] = time_split_json(times);
  j["time_split_note"] =
      "seconds; parallel parts (load_scenes, pipeline, metrics, write_results, overlays_2d) are summed over the "
      "worker threads; push_sim, views_3d and charts (VTK) run on the calling thread while the workers go on";
  j["config"] = json(meta.config);
  j["versions"] = versions_json();
  j["machine"] = machine_json();
  return j;
}

void write_bench_metrics_json(std::ostream& out, const std::vector<SceneScore>& scenes, const Summary& summary,
                              const TimeSplit& times, const BenchMeta& meta) {
  // The same bytes as dumping one JSON value with per_scene inside, but
  // each scene is built, dumped and written alone: a JSON tree (or text) of
  // thousands of scenes would grow the bench's peak memory with the dataset.
  std::string head = bench_metrics_head(scenes, summary, times, meta).dump(2);
  head.pop_back();  // the closing brace
  while (!head.empty() && head.back() == '\n') head.pop_back();
  out << head << ",\n  \"per_scene\": ";
  if (scenes.empty()) {
    out << "[]\n}\n";
    return;
  }
  out << "[\n";
  std::string indented;
  for (size_t i = 0; i < scenes.size(); ++i) {
    // JSON strings hold no raw newline, so indenting after each one is safe.
    const std::string one = json(scene_to_json(scenes[i])).dump(2);
    indented.assign("    ");
    for (char c : one) {
      indented += c;
      if (c == '\n') indented += "    ";
    }
    indented += i + 1 < scenes.size() ? ",\n" : "\n";
    out << indented;
  }
  out << "  ]\n}\n";
}

std::string bench_summary_file(const Summary& summary, const std::string& scenes_dir, const std::string& completion,
                               const std::string& target) {
  json b;
  b["format"] = "pushview-summary/1";
  b["summary"] = json(summary_to_json(summary));
  b["target"] = target;
  b["scenes_dir"] = scenes_dir;
  b["completion"] = completion;
  b["versions"] = json(versions_json());
  return b.dump(2) + "\n";
}

std::string summary_line(const Summary& summary) {
  std::string out;
  for (const auto& name : summary_metric_names()) {
    const auto x = summary_value(summary, name);
    char buf[96];
    std::snprintf(buf, sizeof buf, x ? " %s %.3f" : " %s n/a", name.c_str(), x ? *x : 0.0);
    out += buf;
  }
  return out;
}

json shard_json(const ShardInfo& s) {
  return {{"index", s.index},
          {"count", s.count},
          {"dataset_scenes", s.dataset_scenes},
          {"dataset_fingerprint", s.dataset_fingerprint}};
}

ShardInfo shard_from_json(const nlohmann::json& j, const std::string& origin) {
  auto int_field = [&](const char* k) {
    if (!j.is_object() || !j.contains(k) || !j[k].is_number_integer())
      throw InputError(origin, std::string("\"shard\" has no integer \"") + k + "\"");
    return j[k].get<int>();
  };
  ShardInfo s;
  s.index = int_field("index");
  s.count = int_field("count");
  s.dataset_scenes = int_field("dataset_scenes");
  if (!j.contains("dataset_fingerprint") || !j["dataset_fingerprint"].is_string())
    throw InputError(origin, "\"shard\" has no \"dataset_fingerprint\"");
  s.dataset_fingerprint = j["dataset_fingerprint"].get<std::string>();
  if (s.count < 1 || s.index < 1 || s.index > s.count || s.dataset_scenes < 0)
    throw InputError(origin, "\"shard\" " + std::to_string(s.index) + "/" + std::to_string(s.count) + " is not a valid shard");
  return s;
}

std::string bench_metrics_csv(const std::vector<SceneScore>& scenes) {
  const std::vector<std::string> est = estimator_names(scenes);
  std::string out =
      "scene,failed,error,fruit,lighting,visible_fraction,status,completion_iou,hidden_iou,branches,recalled,lines,"
      "lines_matched,push_plausible,push_outcome,target_hit,size_error,total_ms";
  for (const auto& e : est) out += "," + e + "_completion_iou," + e + "_hidden_iou," + e + "_completion_ms";
  out += "\n";
  for (const auto& s : scenes) {
    std::optional<double> plaus;
    if (s.plausibility.applies) plaus = s.plausibility.plausible ? 1.0 : 0.0;
    out += csv_field(s.id) + "," + (s.error.empty() ? "0" : "1") + "," + csv_field(s.error) + "," +
           csv_field(s.fruit) + "," + csv_field(s.lighting) + "," +
           (s.scored ? csv_num(s.visible_fraction) : "") + "," + s.status + "," +
           (s.scored ? csv_num(s.completion_iou) : "") + "," + (s.scored ? csv_num(s.hidden_iou) : "") + "," +
           std::to_string(s.lines.branches) + "," + std::to_string(s.lines.recalled) + "," +
           std::to_string(s.lines.lines) + "," + std::to_string(s.lines.lines_matched) + "," + csv_num(plaus) +
           "," + csv_num(s.push_outcome) + "," + (s.scored ? (s.target_hit ? "1" : "0") : "") + "," +
           csv_num(s.size_error) + "," + csv_num(metrics::stage_ms(s.timings_ms, "total"));
    for (const auto& name : est) {
      const EstimatorScore* found = nullptr;
      for (const auto& e : s.estimators)
        if (e.name == name) found = &e;
      if (found && found->error.empty())
        out += "," + csv_num(found->completion_iou) + "," + csv_num(found->hidden_iou) + "," +
               csv_num(found->completion_ms);
      else
        out += ",,,";
    }
    out += "\n";
  }
  return out;
}

}  // namespace pushview
