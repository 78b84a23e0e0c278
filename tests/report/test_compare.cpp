// compare: reading bench outputs, config differences, the side-by-side
// page with deltas; plus the summary pooling, JSON round trip of scene
// scores and the failure list.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "report/compare.hpp"
#include "core/input_error.hpp"
#include "report/report_html.hpp"
#include "metrics/scores.hpp"

using namespace pushview;
namespace fs = std::filesystem;

namespace {

SceneScore score(const std::string& id, double vf, double iou, int branches, int recalled, const std::string& light) {
  SceneScore s;
  s.id = id;
  s.scored = true;
  s.fruit = "apple";
  s.lighting = light;
  s.visible_fraction = vf;
  s.status = "ok";
  s.completion_iou = iou;
  s.hidden_iou = iou / 2;
  s.lines.branches = branches;
  s.lines.recalled = recalled;
  s.lines.lines = 2;
  s.lines.lines_matched = 1;
  EstimatorScore e;
  e.name = "ellipse";
  e.completion_iou = iou;
  e.hidden_iou = iou / 2;
  e.completion_ms = 1.5;
  e.total_ms = 20.0;
  s.estimators.push_back(e);
  return s;
}

void write_output(const fs::path& dir, const std::vector<SceneScore>& scenes, double rho) {
  fs::create_directories(dir);
  nlohmann::json j;
  j["summary"] = summary_to_json(summarize(scenes));
  j["config"] = {{"completion", "ellipse"}, {"hough2d", {{"rho_th_px", rho}}}};
  for (const auto& s : scenes) j["per_scene"].push_back(scene_to_json(s));
  std::ofstream(dir / "metrics.json") << j.dump();
}

}  // namespace

TEST_CASE("summary pools line counts and averages the rest", "[scores]") {
  std::vector<SceneScore> v{score("a", 0.3, 0.8, 2, 1, "sunny"), score("b", 0.8, 0.6, 1, 1, "dusk")};
  v[0].plausibility = {true, true, 1, ""};
  v[1].plausibility = {true, false, 1, "far"};
  SceneScore failed;
  failed.id = "c";
  failed.error = "load: bad";
  v.push_back(failed);
  const Summary s = summarize(v);
  CHECK(s.scenes == 2);
  CHECK(*s.completion_iou == Approx(0.7));
  CHECK(*s.line_recall == Approx(2.0 / 3.0));  // pooled, not the mean 0.75 of the ratios
  CHECK(*s.line_precision == Approx(0.5));
  CHECK(*s.push_plausibility == Approx(0.5));
  CHECK_FALSE(s.push_outcome.has_value());
  const auto groups = group_summaries(v, GroupBy::VisibleBin);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0].first == "[0.2,0.45)");
  CHECK(groups[1].first == "[0.7,1.0]");
  CHECK(visible_bin(0.45) == "[0.45,0.7)");
  CHECK(visible_bin(1.0) == "[0.7,1.0]");
  // Round trip through JSON.
  const SceneScore back = scene_from_json(scene_to_json(v[1]));
  CHECK(back.id == "b");
  CHECK(back.completion_iou == 0.6);
  CHECK(back.lines.recalled == 1);
  CHECK(back.plausibility.applies);
  CHECK_FALSE(back.plausibility.plausible);
  CHECK(back.estimators.size() == 1);
  CHECK(*back.estimators[0].completion_ms == 1.5);
  // Failures: the load failure first, then the implausible push.
  const auto fails = failure_list(v);
  REQUIRE(fails.size() == 2);
  CHECK(fails[0].first == 2);
  CHECK(fails[1].first == 1);
  CHECK(fails[1].second.find("implausible push: far") != std::string::npos);
}

TEST_CASE("compare two bench outputs", "[compare]") {
  const fs::path root = fs::temp_directory_path() / "pushview_test_compare";
  fs::remove_all(root);
  write_output(root / "a", {score("s1", 0.3, 0.5, 1, 0, "sunny"), score("s2", 0.8, 0.9, 1, 1, "dusk")}, 25);
  write_output(root / "b", {score("s1", 0.3, 0.7, 1, 1, "sunny"), score("s2", 0.8, 0.85, 1, 1, "dusk")}, 15);
  const BenchOutput a = read_bench_output((root / "a").string());
  CHECK(a.scenes.size() == 2);
  CHECK(*a.summary.at("completion_iou") == Approx(0.7));
  const BenchOutput b = read_bench_output((root / "b").string());
  const auto diffs = config_differences(a.meta["config"], b.meta["config"]);
  REQUIRE(diffs.size() == 1);
  CHECK(diffs[0] == "hough2d.rho_th_px: 25.0 → 15.0");
  const std::string page = compare_html(a, b, false);
  CHECK(page.find("+0.075") != std::string::npos);  // completion IoU 0.700 -> 0.775
  CHECK(page.find("+0.200") != std::string::npos);  // s1 changed most
  CHECK(page.find("-0.050") != std::string::npos);  // s2 got worse
  CHECK(page.find("[0.2,0.45)") != std::string::npos);
  CHECK(page.find("src=\"http") == std::string::npos);
  const std::string path = write_compare((root / "a").string(), (root / "b").string(), (root / "out").string(), false);
  CHECK(fs::exists(path));
  CHECK_THROWS_AS(read_bench_output((root / "missing").string()), InputError);
}

// The paired intervals on the page and the console: a gain on every scene is
// beyond the scene spread, an unchanged metric is not.
TEST_CASE("compare gives each delta its paired bootstrap interval", "[compare]") {
  const fs::path root = fs::temp_directory_path() / "pushview_test_compare_ci";
  fs::remove_all(root);
  std::vector<SceneScore> va, vb;
  for (int i = 0; i < 12; ++i) {
    const std::string id = "s" + std::to_string(i);
    va.push_back(score(id, 0.5, 0.4 + 0.03 * i, 2, 1, "sunny"));
    vb.push_back(score(id, 0.5, 0.5 + 0.03 * i, 2, 1, "sunny"));  // +0.1 on every scene
  }
  write_output(root / "a", va, 25);
  write_output(root / "b", vb, 25);
  const BenchOutput a = read_bench_output((root / "a").string()), b = read_bench_output((root / "b").string());
  const std::string page = compare_html(a, b, false);
  CHECK(page.find("95% CI (paired)") != std::string::npos);
  CHECK(page.find("+0.100 &hellip; +0.100") != std::string::npos);
  const std::string text = compare_text(a, b);
  CHECK(text.find("over the 12 scenes in both") != std::string::npos);
  CHECK(text.find("completion_iou     +0.100  95% CI [+0.100, +0.100]  beyond the scene spread") != std::string::npos);
  CHECK(text.find("line_recall        +0.000  95% CI [+0.000, +0.000]  within the scene spread") != std::string::npos);
  // An interval end that three decimals would show as 0 keeps its sign.
  auto tiny = vb;
  for (auto& sc : tiny) sc.hidden_iou = sc.completion_iou / 2 + 2e-4;
  write_output(root / "c", tiny, 25);
  const std::string t2 = compare_text(b, read_bench_output((root / "c").string()));
  CHECK(t2.find("hidden_iou         +0.000  95% CI [+2.0e-04, +2.0e-04]  beyond the scene spread") != std::string::npos);
  // One scene only in common: no intervals, said in words.
  const BenchOutput one{a.dir, a.meta, a.summary, {a.scenes[0]}};
  CHECK(compare_text(one, b).find("fewer than two scenes") != std::string::npos);
}

// A metrics.json row written by another tool may carry any JSON type in any
// field (docs/format.md, "metrics.json"); scene_from_json keeps the default
// for a mistyped field instead of throwing json::type_error, and clamps
// out-of-range counts instead of an undefined cast.
TEST_CASE("a metrics.json row with mistyped fields reads as defaults", "[scores]") {
  const auto row = nlohmann::json::parse(R"({"id": "x", "scored": 1, "target_hit": "yes", "completion_iou": "0.5",
      "lines": {"branches": 1e300, "recalled": -1e300, "lines": null, "matched": [1]},
      "plausibility_branch": 1e40, "estimators": [5, {"name": 3, "target_hit": 1, "total_ms": 2.5}]})");
  SceneScore s;
  REQUIRE_NOTHROW(s = scene_from_json(row));
  CHECK(s.id == "x");
  CHECK_FALSE(s.scored);
  CHECK_FALSE(s.target_hit);
  CHECK(s.completion_iou == 0.0);
  CHECK(s.lines.branches == 1000000000);
  CHECK(s.lines.recalled == -1);
  CHECK(s.lines.lines == 0);
  CHECK(s.plausibility.branch_id == 1000000000);
  REQUIRE(s.estimators.size() == 2);
  CHECK(s.estimators[1].name.empty());
  CHECK(s.estimators[1].total_ms == 2.5);
  CHECK_NOTHROW(scene_from_json(nlohmann::json::array()));
}

TEST_CASE("a scene's no_branch_reason round-trips through metrics.json and names itself in the failure list",
          "[scores]") {
  SceneScore s = score("nb", 0.5, 0.8, 1, 1, "dusk");
  s.status = "no_branch";
  s.no_branch_reason = "occluder_without_depth";
  s.plausibility.applies = true;
  s.plausibility.plausible = false;
  s.plausibility.reason = "status no_branch, no push";
  const nlohmann::json j = scene_to_json(s);
  CHECK(j["no_branch_reason"] == "occluder_without_depth");
  CHECK(scene_from_json(j).no_branch_reason == "occluder_without_depth");
  CHECK(failure_reason(s, nullptr).find("(occluder_without_depth)") != std::string::npos);
  // Another status carries no reason, and writes none.
  CHECK_FALSE(scene_to_json(score("ok", 0.5, 0.8, 1, 1, "dusk")).contains("no_branch_reason"));
}
