// Implements the side-by-side comparison of two bench outputs (compare.hpp).
#include "report/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include "dataset/atomic_write.hpp"
#include "dataset/json_file.hpp"
#include "metrics/bootstrap.hpp"
#include "report/html_util.hpp"
#include "core/input_error.hpp"
#include "render/charts.hpp"
#include "render/offscreen.hpp"

namespace pushview {

namespace fs = std::filesystem;
using nlohmann::json;
using html::escape;
using html::num;

BenchOutput read_bench_output(const std::string& dir) {
  const std::string path = (fs::path(dir) / "metrics.json").string();
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(path, fs::exists(dir, ec) ? "file not found (not a bench output directory?)" : "directory not found");
  BenchOutput b;
  b.dir = dir;
  b.meta = read_json_file(path);
  b.summary = summary_from_json(b.meta, path);
  if (b.meta.contains("per_scene") && b.meta["per_scene"].is_array())
    for (const auto& s : b.meta["per_scene"]) b.scenes.push_back(scene_from_json(s));
  b.meta.erase("per_scene");
  return b;
}

namespace {

void flatten(const json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else {
    out[prefix] = j.dump();
  }
}

// B − A; green when B is better (higher, or lower with lower_is_better).
// Differences below the shown precision count as none.
std::string delta_cell(const std::optional<double>& a, const std::optional<double>& b, bool lower_is_better = false) {
  if (!a || !b) return "<td data-v=\"0\">&ndash;</td>";
  double d = *b - *a;
  if (std::abs(d) < 5e-4) d = 0.0;
  const double better = lower_is_better ? -d : d;
  const char* cls = better > 0 ? "good" : better < 0 ? "bad" : "";
  return "<td data-v=\"" + num(d, 6) + "\"><span class=\"" + cls + "\">" + html::signed_num(d) + "</span></td>";
}

std::string val_cell(const std::optional<double>& v, int decimals = 3) {
  return "<td data-v=\"" + (v ? num(v, 6) : std::string("-1e9")) + "\">" + num(v, decimals) + "</td>";
}

std::string label(const BenchOutput& b, const char* which) {
  std::string l = std::string(which) + ": " + b.dir;
  if (b.meta.contains("config") && b.meta["config"].contains("completion"))
    l += " (completion " + b.meta["config"]["completion"].get<std::string>() + ")";
  return l;
}

void group_table(std::ostringstream& o, const BenchOutput& a, const BenchOutput& b, GroupBy by) {
  const auto ga = group_summaries(a.scenes, by), gb = group_summaries(b.scenes, by);
  std::vector<std::string> keys;
  for (const auto& g : ga) keys.push_back(g.first);
  for (const auto& g : gb)
    if (std::find(keys.begin(), keys.end(), g.first) == keys.end()) keys.push_back(g.first);
  if (by != GroupBy::VisibleBin) std::sort(keys.begin(), keys.end());
  else {
    std::vector<std::string> ordered;
    for (const auto& bin : visible_bins())
      if (std::find(keys.begin(), keys.end(), bin) != keys.end()) ordered.push_back(bin);
    keys = ordered;
  }
  auto find = [](const std::vector<std::pair<std::string, Summary>>& g, const std::string& k) {
    for (const auto& x : g)
      if (x.first == k) return x.second;
    return Summary{};
  };
  o << "<h3>By " << to_string(by) << "</h3><table class=\"sortable\"><thead><tr><th>" << to_string(by)
    << "</th><th>scenes A/B</th>";
  for (const auto& m : summary_metric_names()) o << "<th>" << m << "<br>A &rarr; B</th><th>&Delta;</th>";
  o << "</tr></thead><tbody>";
  for (const auto& k : keys) {
    const Summary sa = find(ga, k), sb = find(gb, k);
    o << "<tr><td>" << escape(k) << "</td><td>" << sa.scenes << "/" << sb.scenes << "</td>";
    for (const auto& m : summary_metric_names()) {
      const auto va = summary_value(sa, m), vb = summary_value(sb, m);
      o << "<td data-v=\"" << (vb ? num(vb, 6) : std::string("-1e9")) << "\">" << num(va) << " &rarr; " << num(vb)
        << "</td>" << delta_cell(va, vb, lower_is_better(m));
    }
    o << "</tr>";
  }
  o << "</tbody></table>";
}

// An interval end: three decimals, or two significant digits when three
// would show a nonzero end as 0 (the verdict beside it must be readable).
std::string bound_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, x != 0.0 && std::abs(x) < 5e-4 ? "%+.1e" : "%+.3f", x);
  return buf;
}

std::string img_png(const std::string& png) {
  return png.empty() ? "" : "<img src=\"" + html::data_uri(png, "image/png") + "\" alt=\"chart\">";
}

}  // namespace

std::vector<std::string> config_differences(const json& a, const json& b) {
  std::map<std::string, std::string> fa, fb;
  flatten(a, "", fa);
  flatten(b, "", fb);
  std::vector<std::string> out;
  for (const auto& [k, v] : fa) {
    auto it = fb.find(k);
    const std::string vb = it == fb.end() ? "(absent)" : it->second;
    if (vb != v) out.push_back(k + ": " + v + " → " + vb);
  }
  for (const auto& [k, v] : fb)
    if (!fa.count(k)) out.push_back(k + ": (absent) → " + v);
  return out;
}

std::string compare_html(const BenchOutput& a, const BenchOutput& b, bool plots) {
  std::ostringstream o;
  o << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>PushView compare</title>"
    << html::style_block() << "</head><body><h1>PushView: A vs B</h1><div class=\"muted\">" << escape(label(a, "A"))
    << "<br>" << escape(label(b, "B")) << "<br>&Delta; = B &minus; A; green: B better, red: B worse. The 95% CI of "
       "&Delta; is a paired percentile bootstrap over the scenes in both runs (2000 resamples): a difference whose "
       "interval holds 0 is within what another draw of scenes could give.</div>";

  o << "<h2>Summary</h2><div class=\"tables\"><div><table class=\"sortable\"><thead><tr><th>metric</th><th>A</th>"
       "<th>B</th><th>&Delta;</th><th>&Delta; 95% CI (paired)</th><th>beyond the scene spread</th></tr></thead><tbody>";
  auto sv = [](const SummaryValues& s, const std::string& k) {
    auto it = s.find(k);
    return it == s.end() ? std::optional<double>() : it->second;
  };
  const auto paired = paired_deltas(a.scenes, b.scenes);
  for (const auto& m : summary_metric_names()) {
    o << "<tr><td>" << m << "</td>" << val_cell(sv(a.summary, m)) << val_cell(sv(b.summary, m))
      << delta_cell(sv(a.summary, m), sv(b.summary, m), lower_is_better(m));
    if (auto it = paired.find(m); it != paired.end())
      o << "<td>" << bound_text(it->second.interval.lo) << " &hellip; " << bound_text(it->second.interval.hi)
        << "</td><td>" << (it->second.differs() ? "yes" : "<span class=\"muted\">no</span>") << "</td>";
    else
      o << "<td>&ndash;</td><td>&ndash;</td>";
    o << "</tr>";
  }
  o << "<tr><td>scenes</td>" << val_cell(sv(a.summary, "scenes"), 0) << val_cell(sv(b.summary, "scenes"), 0)
    << delta_cell(sv(a.summary, "scenes"), sv(b.summary, "scenes")) << "<td colspan=\"2\" class=\"muted\">"
    << (paired.empty() ? 0 : paired.begin()->second.pairs) << " scenes in both</td></tr>";
  auto wall = [](const BenchOutput& x) -> std::optional<double> {
    if (x.meta.contains("time_split_s") && x.meta["time_split_s"].contains("wall_total"))
      return x.meta["time_split_s"]["wall_total"].get<double>();
    return std::nullopt;
  };
  o << "<tr><td>bench wall s</td>" << val_cell(wall(a), 1) << val_cell(wall(b), 1) << delta_cell(wall(a), wall(b), true)
    << "<td></td><td></td></tr></tbody></table></div>";

  const auto diffs = config_differences(a.meta.value("config", json::object()), b.meta.value("config", json::object()));
  o << "<div><h3>Config differences</h3>";
  if (diffs.empty())
    o << "<p class=\"muted\">none</p>";
  else {
    o << "<table><tbody>";
    for (const auto& d : diffs) o << "<tr><td><code>" << escape(d) << "</code></td></tr>";
    o << "</tbody></table>";
  }
  o << "</div></div>";

  if (plots) {
    try {
      render::Series sa{"A", {}, {}}, sb{"B", {}, {}};
      std::vector<std::string> cats;
      for (const auto& m : summary_metric_names()) {
        if (!sv(a.summary, m) && !sv(b.summary, m)) continue;
        cats.push_back(m);
        sa.y.push_back(sv(a.summary, m).value_or(0.0));
        sb.y.push_back(sv(b.summary, m).value_or(0.0));
      }
      render::Series ba{"A completion IoU", {}, {}}, bb{"B completion IoU", {}, {}};
      std::vector<std::string> bins;
      const auto ga = group_summaries(a.scenes, GroupBy::VisibleBin), gb = group_summaries(b.scenes, GroupBy::VisibleBin);
      for (const auto& [k, s] : ga)
        for (const auto& [k2, s2] : gb)
          if (k == k2) {
            bins.push_back(k);
            ba.y.push_back(s.completion_iou.value_or(0.0));
            bb.y.push_back(s2.completion_iou.value_or(0.0));
          }
      o << "<div class=\"plots\">";
      if (!cats.empty()) o << img_png(render::encode_png(render::bar_chart("Summary", cats, "score", {sa, sb}, 760, 320)));
      if (!bins.empty())
        o << img_png(render::encode_png(
            render::bar_chart("Completion IoU by visible fraction", bins, "IoU", {ba, bb}, 480, 320)));
      o << "</div>";
    } catch (const std::exception& e) {
      o << "<p class=\"bad\">charts: " << escape(e.what()) << "</p>";
    }
  }

  o << "<h2>By group</h2>";
  group_table(o, a, b, GroupBy::VisibleBin);
  group_table(o, a, b, GroupBy::Fruit);
  group_table(o, a, b, GroupBy::Lighting);

  // Completion estimators present in both.
  const auto ea = estimator_names(a.scenes), eb = estimator_names(b.scenes);
  std::vector<std::string> names = ea;
  for (const auto& n : eb)
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  if (!names.empty()) {
    o << "<h2>Completion estimators</h2><table class=\"sortable\"><thead><tr><th>estimator</th><th>bin</th>"
         "<th>IoU A</th><th>IoU B</th><th>&Delta;</th><th>hidden A</th><th>hidden B</th><th>&Delta;</th>"
         "<th>ms A</th><th>ms B</th></tr></thead><tbody>";
    std::vector<std::string> bins = visible_bins();
    bins.push_back("all");
    for (const auto& n : names)
      for (const auto& bin : bins) {
        std::function<bool(const SceneScore&)> keep = nullptr;
        if (bin != "all") keep = [bin](const SceneScore& s) { return visible_bin(s.visible_fraction) == bin; };
        const auto xa = summarize_estimator(a.scenes, n, keep), xb = summarize_estimator(b.scenes, n, keep);
        if (xa.scenes == 0 && xb.scenes == 0) continue;
        auto opt = [](const EstimatorSummary& e, double v) { return e.scenes ? std::optional<double>(v) : std::nullopt; };
        o << "<tr><td>" << escape(n) << "</td><td>" << escape(bin) << "</td>" << val_cell(opt(xa, xa.completion_iou))
          << val_cell(opt(xb, xb.completion_iou)) << delta_cell(opt(xa, xa.completion_iou), opt(xb, xb.completion_iou))
          << val_cell(opt(xa, xa.hidden_iou)) << val_cell(opt(xb, xb.hidden_iou))
          << delta_cell(opt(xa, xa.hidden_iou), opt(xb, xb.hidden_iou)) << val_cell(xa.completion_ms, 2)
          << val_cell(xb.completion_ms, 2) << "</tr>";
      }
    o << "</tbody></table>";
  }

  // Scenes in both, largest completion IoU change first.
  std::map<std::string, const SceneScore*> by_id;
  for (const auto& s : b.scenes) by_id[s.id] = &s;
  struct Row {
    const SceneScore *a, *b;
    double d;
  };
  std::vector<Row> rows;
  for (const auto& s : a.scenes)
    if (auto it = by_id.find(s.id); it != by_id.end()) rows.push_back({&s, it->second, it->second->completion_iou - s.completion_iou});
  std::stable_sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return std::abs(x.d) > std::abs(y.d); });
  o << "<h2>Scenes (" << rows.size() << " in both, largest change first)</h2><table class=\"sortable\"><thead><tr>"
       "<th>scene</th><th>visible</th><th>status A</th><th>status B</th><th>IoU A</th><th>IoU B</th><th>&Delta;</th>"
       "<th>recalled A</th><th>recalled B</th><th>plausible A</th><th>plausible B</th></tr></thead><tbody>";
  auto pl = [](const SceneScore& s) {
    return s.plausibility.applies ? std::optional<double>(s.plausibility.plausible ? 1.0 : 0.0) : std::nullopt;
  };
  for (const auto& r : rows)
    o << "<tr><td>" << escape(r.a->id) << "</td>" << val_cell(r.a->visible_fraction, 2) << "<td>"
      << escape(r.a->status) << "</td><td>" << escape(r.b->status) << "</td>" << val_cell(r.a->completion_iou)
      << val_cell(r.b->completion_iou) << delta_cell(r.a->completion_iou, r.b->completion_iou) << "<td>"
      << r.a->lines.recalled << "/" << r.a->lines.branches << "</td><td>" << r.b->lines.recalled << "/"
      << r.b->lines.branches << "</td>" << val_cell(pl(*r.a), 0) << val_cell(pl(*r.b), 0) << "</tr>";
  o << "</tbody></table>" << html::sort_script() << "</body></html>\n";
  return o.str();
}

std::string compare_text(const BenchOutput& a, const BenchOutput& b) {
  const auto paired = paired_deltas(a.scenes, b.scenes);
  std::ostringstream o;
  char line[160];
  for (const auto& m : summary_metric_names()) {
    const auto it = paired.find(m);
    if (it == paired.end()) continue;
    const PairedDelta& p = it->second;
    std::snprintf(line, sizeof line, "  %-18s %+.3f  95%% CI [%s, %s]  %s\n", m.c_str(), p.delta,
                  bound_text(p.interval.lo).c_str(), bound_text(p.interval.hi).c_str(),
                  p.differs() ? "beyond the scene spread" : "within the scene spread");
    o << line;
  }
  if (paired.empty()) return "compare: fewer than two scenes scored in both runs; no intervals\n";
  return "compare: B - A over the " + std::to_string(paired.begin()->second.pairs) +
         " scenes in both (paired bootstrap, 2000 resamples)\n" + o.str();
}

std::string write_compare(const BenchOutput& a, const BenchOutput& b, const std::string& out_dir, bool plots) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, "cannot create the output directory: " + ec.message());
  const std::string path = (fs::path(out_dir) / "compare.html").string();
  write_file_atomic(path, compare_html(a, b, plots));
  return path;
}

std::string write_compare(const std::string& a_dir, const std::string& b_dir, const std::string& out_dir, bool plots) {
  return write_compare(read_bench_output(a_dir), read_bench_output(b_dir), out_dir, plots);
}

}  // namespace pushview
