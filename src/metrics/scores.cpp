// Implements per-scene scores, summaries, groupings and their JSON (scores.hpp).
#include "metrics/scores.hpp"

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

namespace pushview {

using nlohmann::json;

Summary summarize(const std::vector<SceneScore>& scenes) {
  std::vector<const SceneScore*> all;
  all.reserve(scenes.size());
  for (const auto& sc : scenes) all.push_back(&sc);
  return summarize(all);
}

Summary summarize(const std::vector<const SceneScore*>& scenes) {
  Summary s;
  double iou = 0, hid = 0, plaus = 0, push = 0, hits = 0, size_err = 0;
  int n_plaus = 0, n_push = 0, n_size = 0;
  long branches = 0, recalled = 0, lines = 0, matched = 0;
  for (const SceneScore* p : scenes) {
    const SceneScore& sc = *p;
    if (!sc.scored) continue;
    ++s.scenes;
    iou += sc.completion_iou;
    hid += sc.hidden_iou;
    hits += sc.target_hit ? 1.0 : 0.0;
    if (sc.target_hit && sc.size_error) {
      ++n_size;
      size_err += *sc.size_error;
    }
    branches += sc.lines.branches;
    recalled += sc.lines.recalled;
    lines += sc.lines.lines;
    matched += sc.lines.lines_matched;
    if (sc.plausibility.applies) {
      ++n_plaus;
      plaus += sc.plausibility.plausible ? 1.0 : 0.0;
    }
    if (sc.push_outcome) {
      ++n_push;
      push += *sc.push_outcome;
    }
  }
  if (s.scenes > 0) {
    s.completion_iou = iou / s.scenes;
    s.hidden_iou = hid / s.scenes;
    s.target_hit_rate = hits / s.scenes;
  }
  if (n_size > 0) s.size_mape = size_err / n_size;
  if (branches > 0) s.line_recall = double(recalled) / branches;
  if (lines > 0) s.line_precision = double(matched) / lines;
  if (n_plaus > 0) s.push_plausibility = plaus / n_plaus;
  if (n_push > 0) s.push_outcome = push / n_push;
  return s;
}

const std::vector<std::string>& summary_metric_names() {
  static const std::vector<std::string> names{"completion_iou",    "hidden_iou",      "line_recall",
                                              "line_precision",    "push_plausibility", "target_hit_rate",
                                              "size_mape",         "push_outcome"};
  return names;
}

bool lower_is_better(const std::string& name) { return name == "size_mape"; }

std::optional<double> summary_value(const Summary& s, const std::string& name) {
  if (name == "completion_iou") return s.completion_iou;
  if (name == "hidden_iou") return s.hidden_iou;
  if (name == "line_recall") return s.line_recall;
  if (name == "line_precision") return s.line_precision;
  if (name == "push_plausibility") return s.push_plausibility;
  if (name == "target_hit_rate") return s.target_hit_rate;
  if (name == "size_mape") return s.size_mape;
  if (name == "push_outcome") return s.push_outcome;
  return std::nullopt;
}

const std::vector<std::string>& visible_bins() {
  static const std::vector<std::string> bins{"[0,0.2)", "[0.2,0.45)", "[0.45,0.7)", "[0.7,1.0]"};
  return bins;
}

std::string visible_bin(double f) {
  const auto& b = visible_bins();
  if (f < 0.2) return b[0];
  if (f < 0.45) return b[1];
  if (f < 0.7) return b[2];
  return b[3];
}

const char* to_string(GroupBy g) {
  switch (g) {
    case GroupBy::Fruit: return "fruit";
    case GroupBy::Lighting: return "lighting";
    case GroupBy::VisibleBin: return "visible fraction";
  }
  return "?";
}

std::string group_key(const SceneScore& s, GroupBy by) {
  switch (by) {
    case GroupBy::Fruit: return s.fruit;
    case GroupBy::Lighting: return s.lighting;
    case GroupBy::VisibleBin: return visible_bin(s.visible_fraction);
  }
  return "";
}

std::vector<std::pair<std::string, Summary>> group_summaries(const std::vector<SceneScore>& scenes, GroupBy by) {
  std::vector<std::string> keys;
  if (by == GroupBy::VisibleBin) keys = visible_bins();
  std::map<std::string, std::vector<SceneScore>> groups;
  for (const auto& s : scenes) {
    if (!s.scored) continue;
    const std::string k = group_key(s, by);
    if (by != GroupBy::VisibleBin && !groups.count(k)) keys.push_back(k);
    groups[k].push_back(s);
  }
  if (by != GroupBy::VisibleBin) std::sort(keys.begin(), keys.end());
  std::vector<std::pair<std::string, Summary>> out;
  for (const auto& k : keys)
    if (groups.count(k)) out.emplace_back(k, summarize(groups[k]));
  return out;
}

std::vector<std::string> estimator_names(const std::vector<SceneScore>& scenes) {
  std::vector<std::string> names;
  for (const auto& s : scenes)
    for (const auto& e : s.estimators)
      if (std::find(names.begin(), names.end(), e.name) == names.end()) names.push_back(e.name);
  return names;
}

EstimatorSummary summarize_estimator(const std::vector<SceneScore>& scenes, const std::string& name,
                                     const std::function<bool(const SceneScore&)>& keep) {
  EstimatorSummary es;
  es.name = name;
  double comp_ms = 0, tot_ms = 0, hits = 0, size_err = 0;
  int n_comp = 0, n_size = 0;
  for (const auto& s : scenes) {
    if (!s.scored || (keep && !keep(s))) continue;
    for (const auto& e : s.estimators) {
      if (e.name != name) continue;
      ++es.scenes;
      es.completion_iou += e.completion_iou;
      es.hidden_iou += e.hidden_iou;
      hits += e.target_hit ? 1.0 : 0.0;
      if (e.target_hit && e.size_error) {
        ++n_size;
        size_err += *e.size_error;
      }
      tot_ms += e.total_ms;
      if (e.completion_ms) {
        comp_ms += *e.completion_ms;
        ++n_comp;
      }
    }
  }
  if (es.scenes > 0) {
    es.completion_iou /= es.scenes;
    es.hidden_iou /= es.scenes;
    es.total_ms = tot_ms / es.scenes;
    es.target_hit_rate = hits / es.scenes;
  }
  if (n_size > 0) es.size_mape = size_err / n_size;
  if (n_comp > 0) es.completion_ms = comp_ms / n_comp;
  return es;
}

namespace {

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
// A number field, or nullopt when it is missing, mistyped or `j` is no object.
std::optional<double> opt_from(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace

json summary_to_json(const Summary& s) {
  json j = json::object();
  for (const auto& name : summary_metric_names()) j[name] = opt(summary_value(s, name));
  j["scenes"] = s.scenes;
  return j;
}

json scene_to_json(const SceneScore& s) {
  json j;
  j["id"] = s.id;
  j["failed"] = !s.error.empty();
  j["error"] = s.error.empty() ? json(nullptr) : json(s.error);
  j["scored"] = s.scored;
  j["fruit"] = s.fruit;
  j["lighting"] = s.lighting;
  j["visible_fraction"] = s.visible_fraction;
  j["status"] = s.status;
  if (!s.no_branch_reason.empty()) j["no_branch_reason"] = s.no_branch_reason;
  j["completion_iou"] = s.completion_iou;
  j["hidden_iou"] = s.hidden_iou;
  j["target_hit"] = s.target_hit;
  j["size_error"] = opt(s.size_error);
  j["lines"] = {{"branches", s.lines.branches},
                {"recalled", s.lines.recalled},
                {"lines", s.lines.lines},
                {"matched", s.lines.lines_matched}};
  j["push_plausibility"] = s.plausibility.applies ? json(s.plausibility.plausible ? 1.0 : 0.0) : json(nullptr);
  j["plausibility_reason"] = s.plausibility.reason;
  j["plausibility_branch"] = s.plausibility.branch_id;
  j["push_outcome"] = opt(s.push_outcome);
  if (s.push_sim) j["push_sim"] = {{"before", s.push_sim->before}, {"after", s.push_sim->after}};
  json t = json::object();
  for (const auto& [k, v] : s.timings_ms) t[k] = v;
  j["timings_ms"] = t;
  json es = json::array();
  for (const auto& e : s.estimators)
    es.push_back({{"name", e.name},
                  {"completion_iou", e.completion_iou},
                  {"hidden_iou", e.hidden_iou},
                  {"target_hit", e.target_hit},
                  {"size_error", opt(e.size_error)},
                  {"completion_ms", opt(e.completion_ms)},
                  {"total_ms", e.total_ms},
                  {"error", e.error.empty() ? json(nullptr) : json(e.error)}});
  j["estimators"] = es;
  return j;
}

SceneScore scene_from_json(const json& j) {
  SceneScore s;
  // Typed lookups that fall back to the default on a missing or mistyped
  // field: json::value throws type_error on a mistyped one, and these rows
  // come from files other tools write (docs/format.md, "metrics.json").
  if (!j.is_object()) return s;
  auto text = [](const json& o, const char* k) {
    return o.is_object() && o.contains(k) && o[k].is_string() ? o[k].get<std::string>() : std::string();
  };
  auto str = [&](const char* k) { return text(j, k); };
  auto num = [](const json& o, const char* k) { return opt_from(o, k).value_or(0.0); };
  // Counts clamped before the cast: a double outside int's range is undefined behaviour.
  auto count = [&](const json& o, const char* k) { return int(std::clamp(num(o, k), -1.0, 1e9)); };
  auto flag = [](const json& o, const char* k) {
    return o.is_object() && o.contains(k) && o[k].is_boolean() && o[k].get<bool>();
  };
  s.id = str("id");
  s.error = str("error");
  s.scored = flag(j, "scored");
  s.fruit = str("fruit");
  s.lighting = str("lighting");
  s.visible_fraction = num(j, "visible_fraction");
  s.status = str("status");
  s.no_branch_reason = str("no_branch_reason");
  s.completion_iou = num(j, "completion_iou");
  s.hidden_iou = num(j, "hidden_iou");
  s.target_hit = flag(j, "target_hit");
  s.size_error = opt_from(j, "size_error");
  if (j.contains("lines") && j["lines"].is_object()) {
    const json& l = j["lines"];
    s.lines.branches = count(l, "branches");
    s.lines.recalled = count(l, "recalled");
    s.lines.lines = count(l, "lines");
    s.lines.lines_matched = count(l, "matched");
  }
  if (auto p = opt_from(j, "push_plausibility")) {
    s.plausibility.applies = true;
    s.plausibility.plausible = *p > 0.5;
  }
  s.plausibility.reason = str("plausibility_reason");
  s.plausibility.branch_id = j.contains("plausibility_branch") ? count(j, "plausibility_branch") : -1;
  s.push_outcome = opt_from(j, "push_outcome");
  if (j.contains("push_sim") && j["push_sim"].is_object())
    s.push_sim = metrics::SimulatedPush{num(j["push_sim"], "before"), num(j["push_sim"], "after")};
  if (j.contains("timings_ms") && j["timings_ms"].is_object())
    for (auto it = j["timings_ms"].begin(); it != j["timings_ms"].end(); ++it)
      if (it->is_number()) s.timings_ms.emplace_back(it.key(), it->get<double>());
  if (j.contains("estimators") && j["estimators"].is_array())
    for (const auto& e : j["estimators"]) {
      EstimatorScore es;
      es.name = text(e, "name");
      es.completion_iou = num(e, "completion_iou");
      es.hidden_iou = num(e, "hidden_iou");
      es.target_hit = flag(e, "target_hit");
      es.size_error = opt_from(e, "size_error");
      es.completion_ms = opt_from(e, "completion_ms");
      es.total_ms = num(e, "total_ms");
      if (e.contains("error") && e["error"].is_string()) es.error = e["error"].get<std::string>();
      s.estimators.push_back(es);
    }
  return s;
}

}  // namespace pushview
