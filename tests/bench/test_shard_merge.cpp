// bench --shard I/N and merge: the shards' slices are balanced and cover the
// dataset once, the merge of the shards writes the metrics.json an unsharded
// bench writes (summary equal exactly, per-scene entries equal), and shards
// that do not cover the dataset exactly once are refused.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "bench/bench.hpp"
#include "bench/bench_merge.hpp"
#include "bench/bench_scenes.hpp"
#include "bench_fixture.hpp"
#include "core/input_error.hpp"
#include "dataset/scene_io.hpp"

using namespace pushview;
using namespace pushview::testing;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path make_dataset(const std::string& name, int n) {
  const fs::path root = fs::temp_directory_path() / name;
  fs::remove_all(root);
  for (int i = 0; i < n; ++i) {
    const std::string id = "s" + std::to_string(10 + i);
    save_scene(drawn_scene(id, (i * 7) % 40), (root / "scenes" / id).string());
  }
  fs::create_directories(root / "scenes" / "z_broken");
  std::ofstream(root / "scenes" / "z_broken" / "scene.json") << "{not json";
  return root;
}

BenchRun bench(const fs::path& scenes, const fs::path& out, int index = 0, int count = 0, bool report = false) {
  BenchOptions opt;
  opt.scenes_dir = scenes.string();
  opt.out_dir = out.string();
  opt.jobs = 2;
  opt.progress = false;
  opt.report = report;
  opt.report_sample = 4;  // fewer than the scenes: cards for the worst 2 failures and a sample only
  opt.report_failure_cards = 2;
  opt.config.completion = "ellipse";
  opt.shard_index = index;
  opt.shard_count = count;
  EstimatorFactory make = [](const RunConfig& c) { return std::make_shared<VisibleOnly>(c.completion); };
  return run_bench(opt, make, nullptr);
}

json read_json(const fs::path& p) { return json::parse(slurp(p)); }

// per_scene without the wall-clock fields, which differ from run to run.
json without_times(json per) {
  for (auto& s : per) {
    s.erase("timings_ms");
    for (auto& e : s["estimators"]) {
      e.erase("total_ms");
      e.erase("completion_ms");
    }
  }
  return per;
}

}  // namespace

TEST_CASE("shard slices are balanced, disjoint and cover the sorted ids", "[shard]") {
  std::vector<BenchScene> all;
  for (int i = 0; i < 11; ++i) all.push_back({"id" + std::to_string(i), "", ""});
  std::vector<std::string> seen;
  for (int i = 1; i <= 4; ++i) {
    const auto part = shard_slice(all, i, 4);
    CHECK(int(part.size()) == shard_size(11, i, 4));
    CHECK((part.size() == 2 || part.size() == 3));
    for (const auto& s : part) seen.push_back(s.id);
  }
  std::sort(seen.begin(), seen.end());
  CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
  CHECK(seen.size() == 11);
  CHECK(shard_size(2, 3, 4) == 0);
  CHECK(parse_shard_spec("2/4") == std::make_pair(2, 4));
  for (const char* bad : {"0/4", "5/4", "1/0", "a/b", "2/4x", "", "2"}) CHECK_THROWS_AS(parse_shard_spec(bad), InputError);
}

TEST_CASE("merging the shards gives the unsharded metrics exactly", "[shard][merge]") {
  const fs::path root = make_dataset("pushview_test_merge", 9);
  const BenchRun whole = bench(root / "scenes", root / "whole", 0, 0, true);
  REQUIRE(whole.scenes.size() == 10);
  REQUIRE(whole.summary.scenes == 9);
  MergeOptions mo;
  for (int i = 1; i <= 3; ++i) {
    const fs::path dir = root / ("shard" + std::to_string(i));
    const BenchRun part = bench(root / "scenes", dir, i, 3, true);
    CHECK(part.scenes.size() == size_t(shard_size(10, i, 3)));
    CHECK(read_json(dir / "metrics.json").contains("shard"));
    mo.shard_dirs.push_back(dir.string());
  }
  std::reverse(mo.shard_dirs.begin(), mo.shard_dirs.end());  // order of the arguments does not matter
  mo.out_dir = (root / "merged").string();
  mo.report = true;
  mo.report_sample = 4;
  mo.report_failure_cards = 2;
  const BenchRun merged = merge_shards(mo);
  CHECK(merged.scenes.size() == 10);

  const json a = read_json(root / "whole" / "metrics.json"), b = read_json(root / "merged" / "metrics.json");
  CHECK(a["summary"] == b["summary"]);  // re-pooled, not averaged: equal to the last bit
  CHECK(a["summary"].dump() == b["summary"].dump());
  CHECK(without_times(a["per_scene"]) == without_times(b["per_scene"]));
  CHECK(a["scenes_total"] == b["scenes_total"]);
  CHECK(a["scenes_failed"] == b["scenes_failed"]);
  CHECK(a["config"] == b["config"]);
  CHECK_FALSE(b.contains("shard"));
  CHECK(b["time_split_s"]["pipeline"].get<double>() >= 0.0);
  CHECK(fs::exists(root / "merged" / "metrics.csv"));
  // The report: the same cards with the same images, read back from the shards' directories.
  auto count = [](const std::string& text, const std::string& what) {
    size_t n = 0;
    for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
    return n;
  };
  const std::string html_whole = slurp(root / "whole" / "report.html"), html_merged = slurp(root / "merged" / "report.html");
  CHECK(html_merged.find("</html>") != std::string::npos);
  CHECK(count(html_whole, "<div class=\"scene") == count(html_merged, "<div class=\"scene"));
  CHECK(count(html_whole, "<div class=\"scene") < 10);  // not every scene has a card
  CHECK(count(html_merged, "data:image/jpeg;base64,") == count(html_whole, "data:image/jpeg;base64,"));
  CHECK(count(html_merged, "data:image/jpeg;base64,") > 0);
  // Image files only for the scenes with a card (the worst failures are
  // kept as the scenes finish; evicted ones lose their files).
  size_t overlays = 0;
  for (const auto& e : fs::directory_iterator(root / "whole")) overlays += fs::exists(e.path() / "report_overlay.jpg");
  CHECK(overlays > 0);
  CHECK(overlays <= count(html_whole, "<div class=\"scene"));
  // metrics.csv: the same rows, minus the timing column.
  auto rows = [](const std::string& csv) {
    std::vector<std::string> out;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) out.push_back(line.substr(0, line.rfind(',')));
    return out;
  };
  CHECK(rows(slurp(root / "whole" / "metrics.csv")).size() == rows(slurp(root / "merged" / "metrics.csv")).size());

  SECTION("a missing shard is refused") {
    MergeOptions m = mo;
    m.shard_dirs.pop_back();
    CHECK_THROWS_WITH(merge_shards(m), Catch::Contains("is missing"));
  }
  SECTION("a shard given twice is refused") {
    MergeOptions m = mo;
    m.shard_dirs.push_back(m.shard_dirs.front());
    CHECK_THROWS_WITH(merge_shards(m), Catch::Contains("given twice"));
  }
  SECTION("a shard with a scene missing is refused") {
    const fs::path f = fs::path(mo.shard_dirs[0]) / "metrics.json";
    json j = read_json(f);
    j["per_scene"].erase(j["per_scene"].begin());
    std::ofstream(f) << j.dump();
    CHECK_THROWS_WITH(merge_shards(mo), Catch::Contains("expected"));
  }
  SECTION("a scene in two shards is refused") {
    const fs::path f0 = fs::path(mo.shard_dirs[0]) / "metrics.json", f1 = fs::path(mo.shard_dirs[1]) / "metrics.json";
    json j0 = read_json(f0), j1 = read_json(f1);
    j0["per_scene"][0] = j1["per_scene"][0];
    std::ofstream(f0) << j0.dump();
    CHECK_THROWS_WITH(merge_shards(mo), Catch::Contains("duplicated scene"));
  }
  SECTION("a shard of another dataset is refused") {
    const fs::path other = make_dataset("pushview_test_merge_other", 4);
    MergeOptions m = mo;
    bench(other / "scenes", other / "shard1", 1, 3);
    m.shard_dirs[m.shard_dirs.size() - 1] = (other / "shard1").string();
    CHECK_THROWS_AS(merge_shards(m), InputError);
  }
  SECTION("a shard header of the wrong type is named, not a json::type_error") {
    const fs::path f = fs::path(mo.shard_dirs[0]) / "metrics.json";
    const json good = read_json(f);
    for (const auto& [key, bad] : std::vector<std::pair<std::string, json>>{
             {"jobs", "two"}, {"config", 5}, {"time_split_s", 1.5}, {"target", false}}) {
      INFO(key);
      json j = good;
      j[key] = bad;
      std::ofstream(f) << j.dump();
      try {
        merge_shards(mo);
        FAIL("merged a shard whose \"" << key << "\" is mistyped");
      } catch (const InputError& e) {
        CHECK(e.file() == f.string());
        CHECK_THAT(e.problem(), Catch::Contains(key));
      }
    }
    json j = good;
    j["config"]["completion"] = 3;
    std::ofstream(f) << j.dump();
    CHECK_THROWS_WITH(merge_shards(mo), Catch::Contains("config.completion"));
  }
  SECTION("an unsharded bench directory is not a shard") {
    MergeOptions m;
    m.shard_dirs = {(root / "whole").string()};
    m.out_dir = (root / "m2").string();
    CHECK_THROWS_WITH(merge_shards(m), Catch::Contains("not a shard"));
  }
}
