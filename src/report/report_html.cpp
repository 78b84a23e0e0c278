// Assembles report.html (report_html.hpp) from the scores and the encoded
// images; the images come in as bytes and go out as base64 data URIs.
#include "report/report_html.hpp"

#include <algorithm>
#include <cstdio>

#include "metrics/bootstrap.hpp"
#include "report/html_util.hpp"

namespace pushview {

namespace {

using html::escape;
using html::num;

std::string ratio(int k, int n) { return std::to_string(k) + "/" + std::to_string(n); }

std::string img(const std::string& bytes, const std::string& mime, const std::string& alt, int width = 0) {
  if (bytes.empty()) return "";
  std::string w = width > 0 ? " width=\"" + std::to_string(width) + "\"" : "";
  return "<img src=\"" + html::data_uri(bytes, mime) + "\" alt=\"" + escape(alt) + "\"" + w + ">";
}

std::string td(const std::optional<double>& v, int decimals = 3) {
  return "<td data-v=\"" + (v ? num(v, 6) : std::string("-1e9")) + "\">" + num(v, decimals) + "</td>";
}

void summary_table(std::ostream& o, const std::string& title, const std::string& col,
                   const std::vector<std::pair<std::string, Summary>>& groups) {
  o << "<div><h3>By " << escape(title) << "</h3><table class=\"sortable\"><thead><tr><th>" << escape(col)
    << "</th><th>scenes</th><th>completion IoU</th><th>hidden IoU</th><th>line recall</th><th>line precision</th>"
       "<th>push plausibility</th><th>target hit rate</th><th>size MAPE</th><th>push outcome</th></tr></thead><tbody>";
  for (const auto& [k, s] : groups)
    o << "<tr><td>" << escape(k) << "</td><td>" << s.scenes << "</td>" << td(s.completion_iou) << td(s.hidden_iou)
      << td(s.line_recall) << td(s.line_precision) << td(s.push_plausibility) << td(s.target_hit_rate)
      << td(s.size_mape) << td(s.push_outcome) << "</tr>";
  o << "</tbody></table></div>";
}

// The summary figures, each with its bootstrap interval over the scenes
// (metrics/bootstrap.hpp): how far it would move on another draw of scenes.
void headline(std::ostream& o, const Summary& s, const std::map<std::string, Interval>& ci, int failed) {
  auto kpi = [&](const char* label, const std::string& metric) {
    o << "<div class=\"kpi\"><b>" << num(summary_value(s, metric)) << "</b><span>" << label << "</span>";
    if (auto it = ci.find(metric); it != ci.end())
      o << "<span class=\"ci\">95% CI " << num(it->second.lo) << "&ndash;" << num(it->second.hi) << "</span>";
    o << "</div>";
  };
  o << "<div class=\"headline\">";
  kpi("completion IoU", "completion_iou");
  kpi("hidden IoU", "hidden_iou");
  kpi("line recall", "line_recall");
  kpi("line precision", "line_precision");
  kpi("push plausibility", "push_plausibility");
  kpi("target hit rate", "target_hit_rate");
  kpi("size MAPE (lower is better)", "size_mape");
  kpi("push outcome (&Delta; visible)", "push_outcome");
  o << "<div class=\"kpi\"><b>" << s.scenes << "</b><span>scenes scored</span></div>";
  o << "<div class=\"kpi\"><b class=\"" << (failed ? "bad" : "good") << "\">" << failed
    << "</b><span>scenes failed</span></div></div>";
}

void estimators_section(std::ostream& o, const std::vector<SceneScore>& scenes, const ReportPlots& plots) {
  const auto names = estimator_names(scenes);
  if (names.size() < 2) return;
  o << "<h2 id=\"estimators\">Completion estimators side by side</h2>"
       "<p class=\"muted\">Each estimator ran the whole pipeline on every scene; IoUs of the completed target mask, "
       "latency of the completion stage and of the whole pipeline per frame.</p><div class=\"tables\"><div>"
       "<table class=\"sortable\"><thead><tr><th>visible fraction</th><th>scenes</th>";
  for (const auto& n : names) o << "<th>" << escape(n) << " IoU</th><th>" << escape(n) << " hidden IoU</th>";
  o << "</tr></thead><tbody>";
  auto row = [&](const std::string& label, const std::function<bool(const SceneScore&)>& keep) {
    std::vector<EstimatorSummary> es;
    for (const auto& n : names) es.push_back(summarize_estimator(scenes, n, keep));
    if (es[0].scenes == 0) return;
    o << "<tr><td>" << escape(label) << "</td><td>" << es[0].scenes << "</td>";
    for (const auto& e : es) o << td(e.completion_iou) << td(e.hidden_iou);
    o << "</tr>";
  };
  for (const auto& bin : visible_bins())
    row(bin, [&](const SceneScore& s) { return visible_bin(s.visible_fraction) == bin; });
  row("all", nullptr);
  o << "</tbody></table></div><div><table class=\"sortable\"><thead><tr><th>estimator</th><th>scenes</th>"
       "<th>completion ms / frame</th><th>pipeline ms / frame</th><th>completion IoU</th><th>hidden IoU</th>"
       "<th>target hit rate</th><th>size MAPE</th></tr></thead><tbody>";
  for (const auto& n : names) {
    const EstimatorSummary e = summarize_estimator(scenes, n);
    o << "<tr><td>" << escape(n) << "</td><td>" << e.scenes << "</td>" << td(e.completion_ms, 2) << td(e.total_ms, 2)
      << td(e.completion_iou) << td(e.hidden_iou) << td(e.target_hit_rate) << td(e.size_mape) << "</tr>";
  }
  o << "</tbody></table></div></div>";
  if (!plots.estimators_by_bin.empty())
    o << "<div class=\"plots\">" << img(plots.estimators_by_bin, "image/png", "estimators by bin") << "</div>";
}

void timing_section(std::ostream& o, const ReportInput& in) {
  o << "<h2 id=\"time\">Time</h2><div class=\"tables\"><div><h3>Pipeline, mean per scene</h3>"
       "<table class=\"sortable\"><thead><tr><th>stage</th><th>ms</th></tr></thead><tbody>";
  for (const auto& [k, v] : in.mean_timings_ms) o << "<tr><td>" << escape(k) << "</td>" << td(v, 2) << "</tr>";
  o << "</tbody></table></div>";
  if (!in.time_split_s.empty()) {
    o << "<div><h3>Bench, seconds</h3><table><thead><tr><th>part</th><th>s</th></tr></thead><tbody>";
    for (const auto& [k, v] : in.time_split_s) o << "<tr><td>" << escape(k) << "</td>" << td(v, 2) << "</tr>";
    o << "</tbody></table><p class=\"muted\" style=\"max-width:440px\">Thread seconds: the parallel parts are "
         "summed over the worker threads, VTK work (push simulation, 3D views, charts) runs on the calling thread "
         "while the workers go on.</p></div>";
  }
  o << "</div>";
}

std::string scene_reason_html(const SceneScore& s) {
  std::string r;
  if (!s.error.empty()) r += "<span class=\"bad\">" + escape(s.error) + "</span><br>";
  if (s.plausibility.applies && !s.plausibility.plausible && !s.plausibility.reason.empty())
    r += "push: " + escape(s.plausibility.reason) + "<br>";
  return r;
}

}  // namespace

std::string failure_reason(const SceneScore& s, double* badness) {
  std::vector<std::string> why;
  double bad = 0;
  char buf[160];
  if (!s.error.empty()) {
    why.push_back(s.error);
    bad += s.scored ? 5 : 10;
  }
  if (s.scored && s.status == "no_fruit") {
    why.push_back("no fruit found");
    bad += 3;
  }
  if (s.scored && s.status != "no_fruit" && s.status != "error" && s.completion_iou < 0.5) {
    std::snprintf(buf, sizeof buf, "completion IoU %.2f", s.completion_iou);
    why.push_back(buf);
    bad += 1 - s.completion_iou;
  }
  if (s.plausibility.applies && !s.plausibility.plausible) {
    why.push_back("implausible push: " + (s.plausibility.reason.empty() ? std::string("?") : s.plausibility.reason) +
                  (s.no_branch_reason.empty() ? "" : " (" + s.no_branch_reason + ")"));
    bad += 1;
  }
  if (s.lines.branches > 0 && s.lines.recalled * 2 < s.lines.branches) {
    std::snprintf(buf, sizeof buf, "branches recalled %d/%d", s.lines.recalled, s.lines.branches);
    why.push_back(buf);
    bad += 1 - double(s.lines.recalled) / s.lines.branches;
  }
  std::string w;
  for (const auto& x : why) w += (w.empty() ? "" : "; ") + x;
  if (badness) *badness = bad;
  return w;
}

std::vector<std::pair<size_t, std::string>> failure_list(const std::vector<SceneScore>& scenes) {
  struct F {
    size_t i;
    double badness;
    std::string why;
  };
  std::vector<F> f;
  for (size_t i = 0; i < scenes.size(); ++i) {
    double bad = 0;
    std::string w = failure_reason(scenes[i], &bad);
    if (!w.empty()) f.push_back({i, bad, std::move(w)});
  }
  std::stable_sort(f.begin(), f.end(), [](const F& a, const F& b) { return a.badness > b.badness; });
  std::vector<std::pair<size_t, std::string>> out;
  for (const auto& x : f) out.emplace_back(x.i, x.why);
  return out;
}

void write_report_html(std::ostream& o, const ReportInput& in, const std::vector<SceneScore>& scenes) {
  auto has_card = [&](size_t i) { return i >= in.images.size() || in.images[i].card; };
  auto scene_link = [&](size_t i) {
    const std::string id = escape(scenes[i].id);
    return has_card(i) ? "<a href=\"#s-" + id + "\">" + id + "</a>" : id;
  };
  int failed = 0;
  for (const auto& s : scenes) failed += s.error.empty() ? 0 : 1;
  const Summary sum = summarize(scenes);
  o << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(in.title) << "</title>"
    << html::style_block() << "</head><body>";
  o << "<h1>" << escape(in.title) << "</h1><div class=\"muted\">" << scenes.size() << " scenes from <code>"
    << escape(in.scenes_dir) << "</code>";
  if (in.meta.contains("versions")) {
    const auto& v = in.meta["versions"];
    o << " &middot; pushview " << escape(v.value("pushview", "?")) << ", OpenCV " << escape(v.value("opencv", "?"))
      << ", VTK " << escape(v.value("vtk", "?"));
  }
  if (in.meta.contains("machine"))
    o << " &middot; " << escape(in.meta["machine"].value("cpu_model", "?")) << " ("
      << in.meta["machine"].value("hardware_threads", 0) << " threads)";
  if (in.meta.contains("config") && in.meta["config"].contains("completion"))
    o << " &middot; completion: " << escape(in.meta["config"]["completion"].get<std::string>());
  if (in.meta.contains("time_split_s"))
    o << " &middot; bench wall " << num(in.meta["time_split_s"].value("wall_total", 0.0), 1) << " s";
  o << "</div>";
  headline(o, sum, summary_intervals(scenes), failed);
  o << "<p class=\"muted\">Definitions: docs/format.md. Line recall and precision are pooled over scenes; the "
       "others are means over the scenes they apply to (push plausibility: target occluded by a branch; push "
       "outcome: scenes with a push model). 95% CI: percentile bootstrap over the scenes (2000 resamples). "
       "Click a table header to sort.</p>";

  o << "<h2 id=\"tables\">Scores by group</h2><div class=\"tables\">";
  summary_table(o, "fruit", "fruit", group_summaries(scenes, GroupBy::Fruit));
  summary_table(o, "lighting", "lighting", group_summaries(scenes, GroupBy::Lighting));
  summary_table(o, "visible fraction", "visible fraction", group_summaries(scenes, GroupBy::VisibleBin));
  o << "</div>";

  o << "<h2 id=\"plots\">Plots</h2><div class=\"plots\">" << img(in.plots.iou_vs_visible, "image/png", "IoU vs visible")
    << img(in.plots.recall_by_lighting, "image/png", "recall by lighting")
    << img(in.plots.stage_times, "image/png", "time per stage") << "</div>";
  if (!in.plots.note.empty()) o << "<p class=\"bad\">" << escape(in.plots.note) << "</p>";

  estimators_section(o, scenes, in.plots);

  const auto fails = failure_list(scenes);
  o << "<h2 id=\"failures\">Failures (" << fails.size() << ")</h2>";
  if (fails.empty())
    o << "<p class=\"good\">No failed or poorly scored scene.</p>";
  else {
    o << "<p class=\"muted\">Scenes that failed to load or run, found no fruit, completed with IoU &lt; 0.5, pushed "
         "implausibly or recalled fewer than half of their branches; worst first.</p>"
         "<table class=\"sortable\"><thead><tr><th>scene</th><th>status</th><th>completion IoU</th><th style=\"text-align:left\">reason</th>"
         "</tr></thead><tbody>";
    const size_t shown = 15;
    for (size_t n = 0; n < fails.size(); ++n) {
      const auto& [i, why] = fails[n];
      const SceneScore& s = scenes[i];
      if (n == shown)
        o << "</tbody></table><details><summary>" << fails.size() - shown
          << " more</summary><table class=\"sortable\"><thead><tr><th>scene</th><th>status</th><th>completion "
             "IoU</th><th style=\"text-align:left\">reason</th></tr></thead><tbody>";
      o << "<tr class=\"fail\"><td>" << scene_link(i) << "</td><td>"
        << escape(s.status.empty() ? "not run" : s.status) << "</td>"
        << td(s.scored ? std::optional<double>(s.completion_iou) : std::nullopt)
        << "<td style=\"text-align:left\">" << escape(why) << "</td></tr>";
    }
    o << "</tbody></table>" << (fails.size() > shown ? "</details>" : "");
  }

  const bool collapse = scenes.size() > kReportOpenTableRows;
  o << "<h2 id=\"scenes\">All scenes (" << scenes.size() << ")</h2>"
    << (collapse ? "<details><summary>show the table</summary>" : "")
    << "<table class=\"sortable\"><thead><tr><th>scene</th><th>fruit</th>"
       "<th>lighting</th><th>visible</th><th>status</th><th>completion IoU</th><th>hidden IoU</th><th>branches "
       "recalled</th><th>lines matched</th><th>push plausible</th><th>push outcome</th><th>ms</th></tr></thead><tbody>";
  for (size_t i = 0; i < scenes.size(); ++i) {
    const SceneScore& s = scenes[i];
    std::optional<double> pl;
    if (s.plausibility.applies) pl = s.plausibility.plausible ? 1.0 : 0.0;
    auto so = [&](double v) { return s.scored ? std::optional<double>(v) : std::nullopt; };
    o << "<tr" << (s.error.empty() ? "" : " class=\"fail\"") << "><td>" << scene_link(i) << "</td><td>"
      << escape(s.fruit) << "</td><td>" << escape(s.lighting) << "</td>"
      << td(so(s.visible_fraction), 2) << "<td>" << escape(s.status) << "</td>" << td(so(s.completion_iou))
      << td(so(s.hidden_iou)) << "<td data-v=\""
      << (s.lines.branches ? double(s.lines.recalled) / s.lines.branches : -1) << "\">"
      << ratio(s.lines.recalled, s.lines.branches) << "</td><td data-v=\""
      << (s.lines.lines ? double(s.lines.lines_matched) / s.lines.lines : -1) << "\">"
      << ratio(s.lines.lines_matched, s.lines.lines) << "</td>" << td(pl, 0) << td(s.push_outcome)
      << td(metrics::stage_ms(s.timings_ms, "total"), 1) << "</tr>";
  }
  o << "</tbody></table>" << (collapse ? "</details>" : "");

  timing_section(o, in);

  o << "<h2 id=\"views\">Per scene</h2><div class=\"legend\">"
       "<span><i class=\"sw\" style=\"background:#3cdc3c\"></i>segmented visible</span>"
       "<span><i class=\"sw\" style=\"background:#ff00ff\"></i>completed mask</span>"
       "<span><i class=\"sw\" style=\"background:#fff\"></i>ground-truth full mask</span>"
       "<span><i class=\"sw\" style=\"background:#ff8c00\"></i>O<sub>f</sub> from the completed centre</span>"
       "<span><i class=\"sw\" style=\"background:#00ffff\"></i>2D lines</span>"
       "<span><i class=\"sw\" style=\"background:#f00\"></i>push point and direction</span>"
       "<span>3D view: detected lines yellow, within d<sub>V</sub> blue, chosen green, push red, ground-truth "
       "branch axes grey</span></div>";
  if (!in.cards_note.empty()) o << "<p class=\"muted\">" << escape(in.cards_note) << "</p>";
  for (size_t i = 0; i < scenes.size(); ++i) {
    const SceneScore& s = scenes[i];
    const SceneImages* im = i < in.images.size() ? &in.images[i] : nullptr;
    if (im && !im->card) continue;
    o << "<div class=\"scene" << (s.error.empty() ? "" : " fail") << "\" id=\"s-" << escape(s.id) << "\">";
    if (im) o << img(im->overlay_jpg, "image/jpeg", s.id + " overlay") << img(im->view3d_jpg, "image/jpeg", s.id + " 3D");
    o << "<div class=\"info\"><b>" << escape(s.id) << "</b><br>" << escape(s.fruit) << ", " << escape(s.lighting)
      << ", visible " << num(s.visible_fraction, 2) << "<br>status <b>" << escape(s.status) << "</b>"
      << (s.no_branch_reason.empty() ? "" : " (" + escape(s.no_branch_reason) + ")") << "<br>";
    if (s.scored)
      o << "completion IoU " << num(s.completion_iou) << ", hidden IoU " << num(s.hidden_iou) << "<br>branches "
        << ratio(s.lines.recalled, s.lines.branches) << " recalled, lines " << ratio(s.lines.lines_matched, s.lines.lines)
        << " matched<br>";
    if (s.plausibility.applies)
      o << "push " << (s.plausibility.plausible ? "<span class=\"good\">plausible</span>" : "<span class=\"bad\">implausible</span>")
        << "<br>";
    if (s.push_outcome) o << "push outcome " << html::signed_num(s.push_outcome) << "<br>";
    for (const auto& e : s.estimators)
      if (s.estimators.size() > 1)
        o << escape(e.name) << ": IoU " << num(e.completion_iou) << ", hidden " << num(e.hidden_iou) << ", "
          << num(e.completion_ms, 1) << " ms<br>";
    o << scene_reason_html(s);
    if (im && !im->note.empty()) o << "<span class=\"muted\">" << escape(im->note) << "</span>";
    o << "</div></div>";
  }
  o << html::sort_script() << "</body></html>\n";
}

}  // namespace pushview
